"""The twenty object kinds of paper 003's database, and the MJCF edit that places them in a scene.

Paper 003 (../shared/papers/003_4a500003e2fd9f27.txt, section III-A) teaches its robot twenty objects "varying in
size and shape (monitor, boxes, chairs, trashcans, people, ...)", each from eight views 45 deg apart on a 1.5 m
circle. This catalogue stands in for them, built from MuJoCo primitives and from meshes generated here (nothing is
downloaded), at realistic sizes in metres.

Object frame: origin on the floor (z = 0 is the lowest point) at the centre of the footprint, x forward (the screen,
the seat's front, the penguin's face), y left, z up. `footprint_radius_m` is the radius of the smallest circle about
that origin holding the footprint, for placement spacing and for routes that must not touch the object.

What makes the paper's problem hard is in the set on purpose:
- Views alike by symmetry. VFH (paper 003, II-C.1) cannot tell a view from its mirror image, and a symmetric object
  gives the same histogram from several viewpoints: trash_can is rotationally symmetric (every view alike),
  trash_can_square repeats every 90 deg, the fan's round foot, lamp base and shade look the same from everywhere,
  and box_small, box_medium, box_large, table_small and bottle_crate repeat every 180 deg and are mirror-symmetric.
- Pairs that share views across objects (so single-view recognition confuses the object, not only the view):
  box_medium's narrow end (0.30 x 0.32 m) is box_small's face; chair's back and office_chair's back are both a
  flat upholstered panel over sparse legs; suitcase's large face and printer's sides are both one large plane with
  a small protrusion; and the pair of our choice, bin_bag and penguin: seen from behind, the penguin is a smooth,
  convex, black surface of the bin bag's size.
- Large flat backs, which the segmentation's wall filter (paper 003, II-B step 4) may remove almost entirely:
  penguin (its back is a large, almost flat ellipsoid: the paper's own example), monitor and suitcase.
- Thin parts that give few depth pixels and clusters that may split: coat_stand, lamp, the fan's pole, chair legs.

Round surfaces: MuJoCo draws primitive cylinders, spheres and ellipsoids with `numslices` x `numstacks` facets,
which sim/visual.py sets to 12 x 6 for sensor cameras, so a primitive trash can would be a 12-sided prism in the
depth image. The large round surfaces (cans, pot, lamp, fan, penguin, bin bag) are therefore meshes generated here
with ROUND_SEGMENTS facets around, a multiple of 8: the paper's eight views, 45 deg apart, then see a round object
facet for facet alike. Thin round parts (poles, legs, bottles, straps) stay primitives.

Placement: `add_objects(placements)` is an MJCF edit for `World.build(config, edit=[...])`. Each placement becomes
ONE body `object.<instance>` welded to the world (no joint), holding every geom of the object, named
`object.<instance>.<part>`; there are no sub-bodies, so geom -> body -> object is one lookup (`object_of_body`).
Being welded to the world, the geoms count as static scene geometry in the renderer's segmentation
(sim/ground_truth.py); they are in group 0 with contype = conaffinity = 1, so the robot collides with them.

A view database is built for one geometry: `object_set_hash` fingerprints the kinds' MJCF (`kind_signature`) so
that a database can be refused once any of its objects' geometry changed.

Imports dm_control only (and the scene textures' folder from sim/assets.py).
"""

from __future__ import annotations

import functools
import hashlib
import math
import re
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from types import MappingProxyType
from typing import Literal

from dm_control import mjcf

from rigbench.sim.assets import scenes_dir

PREFIX = "object"
SEP = "."
_INSTANCE_RE = re.compile(r"^[A-Za-z0-9_]+$")
_PART_RE = re.compile(r"^[a-z0-9_]+$")

# Facets around a generated round mesh: a multiple of 8, so views 45 deg apart (paper 003, III-A) see the same facets.
ROUND_SEGMENTS = 48
# Rings from pole to pole of a generated ellipsoid mesh.
ELLIPSOID_STACKS = 24
# Generated coordinates are rounded to a micrometre: the signature text then does not depend on the last bit of a
# platform's sin and cos.
_DECIMALS = 6

GeomType = Literal["box", "cylinder", "capsule", "ellipsoid", "sphere", "mesh"]
Vec3 = tuple[float, float, float]


# ---------------------------------------------------------------------------------------------- parts and meshes


@dataclass(frozen=True, slots=True)
class Mesh:
    """A closed triangle mesh in its geom's frame: flat (x, y, z, ...) vertices in metres, faces counter-clockwise
    seen from outside (MuJoCo derives the normals and the inertia from this orientation)."""

    vertices_m: tuple[float, ...]
    faces: tuple[int, ...]


@dataclass(frozen=True, slots=True)
class Part:
    """One geom of an object, in the object frame.

    size_m: MuJoCo's half-sizes for the type (box: 3 half-lengths; cylinder and capsule: radius and half-length, or
      the radius alone with `fromto_m`; ellipsoid: 3 semi-axes; sphere: radius); empty for a mesh.
    Orientation, unit-free so that a scene's `<compiler angle>` cannot change it: `xyaxes` (the geom's x and y axes
    in the object frame), `zaxis` (its z axis), or `fromto_m` (capsule and cylinder ends, instead of pos_m); none of
    them means aligned with the object frame.
    """

    name: str
    type: GeomType
    material: str
    size_m: tuple[float, ...] = ()
    pos_m: Vec3 = (0.0, 0.0, 0.0)
    xyaxes: tuple[float, float, float, float, float, float] | None = None
    zaxis: Vec3 | None = None
    fromto_m: tuple[float, float, float, float, float, float] | None = None
    mesh: Mesh | None = None

    def __post_init__(self) -> None:
        if not _PART_RE.match(self.name):
            raise ValueError(f"part name {self.name!r} must match {_PART_RE.pattern}")
        if (self.type == "mesh") != (self.mesh is not None):
            raise ValueError(f"part {self.name!r}: a mesh part needs a mesh, and only a mesh part has one")
        if sum(v is not None for v in (self.xyaxes, self.zaxis, self.fromto_m)) > 1:
            raise ValueError(f"part {self.name!r}: give at most one of xyaxes, zaxis, fromto_m")
        if self.material not in MATERIALS:
            raise ValueError(f"part {self.name!r}: unknown material {self.material!r}")


@dataclass(frozen=True, slots=True)
class Material:
    """A colour (RGBA, 0-1), optionally tinting one of the scene textures (scenes/textures/<texture>.png, cube-mapped,
    so only for primitives: generated meshes carry no texture coordinates)."""

    rgba: tuple[float, float, float, float]
    texture: str | None = None
    specular: float = 0.1
    shininess: float = 0.1


MATERIALS: Mapping[str, Material] = MappingProxyType({
    "cardboard": Material((0.80, 0.62, 0.42, 1.0), "concrete"),
    "tape": Material((0.72, 0.55, 0.35, 1.0)),
    "plastic_black": Material((0.10, 0.10, 0.11, 1.0), specular=0.3),
    "plastic_dark": Material((0.22, 0.22, 0.24, 1.0)),
    "plastic_grey": Material((0.55, 0.56, 0.58, 1.0)),
    "plastic_white": Material((0.88, 0.88, 0.85, 1.0)),
    "metal": Material((0.60, 0.62, 0.66, 1.0), "metal", specular=0.3),
    "metal_dark": Material((0.30, 0.31, 0.33, 1.0), "metal", specular=0.3),
    "steel": Material((0.62, 0.64, 0.67, 1.0), specular=0.4),  # untextured: used on meshes
    "wood": Material((1.0, 1.0, 1.0, 1.0), "wood"),
    "fabric_blue": Material((0.40, 0.50, 0.90, 1.0), "fabric"),
    "fabric_red": Material((0.80, 0.30, 0.25, 1.0), "fabric"),
    "screen": Material((1.0, 1.0, 1.0, 1.0), "monitor"),
    "foliage": Material((0.85, 1.0, 0.85, 1.0), "plant"),
    "terracotta": Material((0.78, 0.42, 0.28, 1.0)),
    "skin": Material((0.87, 0.70, 0.58, 1.0)),
    "shirt": Material((0.30, 0.55, 0.75, 1.0), "fabric"),
    "trousers": Material((0.20, 0.22, 0.32, 1.0), "fabric"),
    "shoes": Material((0.12, 0.10, 0.10, 1.0)),
    "penguin_black": Material((0.07, 0.08, 0.10, 1.0), specular=0.2),
    "penguin_white": Material((0.95, 0.95, 0.93, 1.0)),
    "penguin_orange": Material((0.95, 0.55, 0.10, 1.0)),
    "bin_bag": Material((0.05, 0.05, 0.06, 1.0), specular=0.5, shininess=0.5),
    "crate_green": Material((0.10, 0.50, 0.25, 1.0)),
    "glass_brown": Material((0.40, 0.20, 0.05, 1.0), specular=0.5, shininess=0.6),
    "suitcase": Material((0.20, 0.30, 0.45, 1.0), specular=0.3),
    "lamp_shade": Material((0.95, 0.90, 0.75, 1.0)),
})


def _r(v: float) -> float:
    return round(float(v), _DECIMALS) + 0.0  # + 0.0 turns -0.0 into 0.0


def frustum_mesh(r_bottom_m: float, r_top_m: float, height_m: float, segments: int = ROUND_SEGMENTS) -> Mesh:
    """A closed truncated cone (a cylinder when the radii are equal): base circle at z = 0, top at z = height_m.

    The facets start at angle 0 (the x axis), so the mesh is symmetric about the xz plane.
    """
    verts: list[float] = []
    for z, r in ((0.0, r_bottom_m), (height_m, r_top_m)):
        for i in range(segments):
            a = 2.0 * math.pi * i / segments
            verts += [_r(r * math.cos(a)), _r(r * math.sin(a)), _r(z)]
    verts += [0.0, 0.0, 0.0, 0.0, 0.0, _r(height_m)]
    bottom_centre, top_centre = 2 * segments, 2 * segments + 1
    faces: list[int] = []
    for i in range(segments):
        j = (i + 1) % segments
        b_i, b_j, t_i, t_j = i, j, segments + i, segments + j
        faces += [b_i, b_j, t_j, b_i, t_j, t_i]  # side, normal outwards
        faces += [bottom_centre, b_j, b_i]  # base, normal down
        faces += [top_centre, t_i, t_j]  # top, normal up
    return Mesh(tuple(verts), tuple(faces))


def ellipsoid_mesh(semi_m: Vec3, *, cut_z_m: float | None = None, segments: int = ROUND_SEGMENTS,
                   stacks: int = ELLIPSOID_STACKS) -> Mesh:
    """A closed ellipsoid centred at the origin; with `cut_z_m` (above -semi_z), cut flat at that height below the
    centre, like a bag slumped on the floor."""
    a, b, c = semi_m
    phi_max = math.pi if cut_z_m is None else math.acos(max(-1.0, min(1.0, cut_z_m / c)))
    verts: list[float] = [0.0, 0.0, _r(c)]  # north pole
    for k in range(1, stacks + 1):
        phi = phi_max * k / stacks
        if cut_z_m is None and k == stacks:
            break
        for i in range(segments):
            t = 2.0 * math.pi * i / segments
            verts += [_r(a * math.sin(phi) * math.cos(t)), _r(b * math.sin(phi) * math.sin(t)), _r(c * math.cos(phi))]
    rings = stacks - 1 if cut_z_m is None else stacks
    south = 1 + rings * segments
    verts += [0.0, 0.0, _r(-c if cut_z_m is None else c * math.cos(phi_max))]  # south pole, or the cut's centre
    faces: list[int] = []
    for i in range(segments):
        j = (i + 1) % segments
        faces += [0, 1 + i, 1 + j]
        last = 1 + (rings - 1) * segments
        faces += [south, last + j, last + i]
    for k in range(rings - 1):
        upper, lower = 1 + k * segments, 1 + (k + 1) * segments
        for i in range(segments):
            j = (i + 1) % segments
            faces += [upper + i, lower + i, lower + j, upper + i, lower + j, upper + j]
    return Mesh(tuple(verts), tuple(faces))


# ---------------------------------------------------------------------------------------------- part helpers


def _yaw_axes(yaw_deg: float) -> tuple[float, float, float, float, float, float]:
    c, s = math.cos(math.radians(yaw_deg)), math.sin(math.radians(yaw_deg))
    return (_r(c), _r(s), 0.0, _r(-s), _r(c), 0.0)


def _box(name: str, half_m: Vec3, centre_m: Vec3, material: str, yaw_deg: float = 0.0) -> Part:
    return Part(name, "box", material, size_m=half_m, pos_m=centre_m,
                xyaxes=_yaw_axes(yaw_deg) if yaw_deg else None)


def _post(name: str, radius_m: float, z0_m: float, z1_m: float, material: str,
          xy_m: tuple[float, float] = (0.0, 0.0)) -> Part:
    """An upright primitive cylinder from z0 to z1 (thin: poles, legs, bottles)."""
    return Part(name, "cylinder", material, size_m=(radius_m, 0.5 * (z1_m - z0_m)),
                pos_m=(xy_m[0], xy_m[1], 0.5 * (z0_m + z1_m)))


def _rod(name: str, kind: Literal["capsule", "cylinder"], radius_m: float, start_m: Vec3, end_m: Vec3,
         material: str) -> Part:
    return Part(name, kind, material, size_m=(radius_m,), fromto_m=(*start_m, *end_m))


def _ellipsoid(name: str, semi_m: Vec3, centre_m: Vec3, material: str, zaxis: Vec3 | None = None) -> Part:
    return Part(name, "ellipsoid", material, size_m=semi_m, pos_m=centre_m, zaxis=zaxis)


def _round(name: str, r_bottom_m: float, r_top_m: float, length_m: float, base_m: Vec3, material: str,
           axis: Vec3 | None = None) -> Part:
    """A generated round mesh (truncated cone) whose base centre is at base_m, along axis (default up)."""
    return Part(name, "mesh", material, pos_m=base_m, zaxis=axis, mesh=frustum_mesh(r_bottom_m, r_top_m, length_m))


def _blob(name: str, semi_m: Vec3, centre_m: Vec3, material: str, cut_z_m: float | None = None) -> Part:
    """A generated ellipsoid mesh (smooth where a primitive would show 12 x 6 facets)."""
    return Part(name, "mesh", material, pos_m=centre_m, mesh=ellipsoid_mesh(semi_m, cut_z_m=cut_z_m))


def _polar(radius_m: float, angle_deg: float, z_m: float) -> Vec3:
    a = math.radians(angle_deg)
    return (_r(radius_m * math.cos(a)), _r(radius_m * math.sin(a)), z_m)


# ---------------------------------------------------------------------------------------------- the twenty kinds
# Every builder returns its parts in the object frame. Heights and footprints are checked against the compiled
# geometry by tests/sim/test_objects.py.


def _monitor() -> tuple[Part, ...]:
    # A 27-inch class screen (0.60 x 0.36 m) 4 cm thick: a thin, flat back, the neck behind its lower half.
    return (
        _box("foot", (0.11, 0.13, 0.008), (-0.03, 0.0, 0.008), "plastic_dark"),
        _box("neck", (0.015, 0.035, 0.10), (-0.035, 0.0, 0.115), "plastic_dark"),
        _box("housing", (0.02, 0.30, 0.18), (0.0, 0.0, 0.30), "plastic_black"),
        _box("display", (0.002, 0.285, 0.165), (0.021, 0.0, 0.305), "screen"),
    )


def _box_small() -> tuple[Part, ...]:
    return (
        _box("carton", (0.16, 0.15, 0.15), (0.0, 0.0, 0.15), "cardboard"),
        _box("tape", (0.16, 0.025, 0.001), (0.0, 0.0, 0.301), "tape"),
    )


def _box_medium() -> tuple[Part, ...]:
    # Long and low: its narrow ends (0.30 wide, 0.32 high) are box_small's faces.
    return (
        _box("carton", (0.30, 0.15, 0.16), (0.0, 0.0, 0.16), "cardboard"),
        _box("tape", (0.30, 0.025, 0.001), (0.0, 0.0, 0.321), "tape"),
    )


def _box_large() -> tuple[Part, ...]:
    # Tall and deep, not a scaled copy: 0.55 x 0.75 x 0.85 m.
    return (
        _box("carton", (0.275, 0.375, 0.425), (0.0, 0.0, 0.425), "cardboard"),
        _box("tape", (0.275, 0.03, 0.001), (0.0, 0.0, 0.851), "tape"),
    )


def _chair() -> tuple[Part, ...]:
    # A wooden four-legged chair, seat at 0.465 m; the back legs run on up as the backrest's posts.
    parts = [_box("seat", (0.21, 0.21, 0.015), (0.0, 0.0, 0.45), "wood")]
    for i, (sx, sy) in enumerate(((1, 1), (1, -1), (-1, 1), (-1, -1))):
        parts.append(_box(f"leg_{i}", (0.015, 0.015, 0.2175), (0.185 * sx, 0.185 * sy, 0.2175), "wood"))
    for i, sy in enumerate((1, -1)):
        parts.append(_box(f"post_{i}", (0.015, 0.015, 0.2025), (-0.185, 0.185 * sy, 0.6675), "wood"))
    parts.append(_box("backrest", (0.012, 0.20, 0.135), (-0.19, 0.0, 0.735), "fabric_blue"))
    return tuple(parts)


def _office_chair() -> tuple[Part, ...]:
    # Five-leg star base on casters, gas column, seat and a tall backrest (its back: a flat panel, like chair's).
    parts = [
        _post("hub", 0.05, 0.05, 0.09, "plastic_black"),
        _post("column", 0.025, 0.09, 0.43, "metal"),
        _box("mechanism", (0.08, 0.08, 0.02), (0.0, 0.0, 0.43), "plastic_black"),
        _box("seat", (0.24, 0.24, 0.04), (0.0, 0.0, 0.49), "fabric_blue"),
        _box("back_bar", (0.02, 0.03, 0.09), (-0.23, 0.0, 0.50), "plastic_black"),
        _box("backrest", (0.03, 0.22, 0.23), (-0.25, 0.0, 0.82), "fabric_blue"),
    ]
    for k in range(5):
        angle = 72.0 * k
        parts.append(_box(f"leg_{k}", (0.15, 0.022, 0.015), _polar(0.15, angle, 0.065), "plastic_black", angle))
        parts.append(Part(f"caster_{k}", "sphere", "plastic_dark", size_m=(0.025,), pos_m=_polar(0.28, angle, 0.025)))
    return tuple(parts)


def _trash_can() -> tuple[Part, ...]:
    # A lidded round bin, slightly tapered: rotationally symmetric, every view alike.
    return (
        _round("body", 0.15, 0.175, 0.42, (0.0, 0.0, 0.0), "steel"),
        _round("rim", 0.185, 0.185, 0.02, (0.0, 0.0, 0.42), "plastic_black"),
    )


def _trash_can_square() -> tuple[Part, ...]:
    return (
        _box("body", (0.15, 0.15, 0.22), (0.0, 0.0, 0.22), "plastic_grey"),
        _box("rim", (0.16, 0.16, 0.01), (0.0, 0.0, 0.45), "plastic_black"),
    )


def _person() -> tuple[Part, ...]:
    # A 1.75 m adult standing, arms down, in the proportions of sim/people/figure.py (hips at 0.90 m, shoulders
    # 0.40 m apart): a static statue, not an actor.
    parts = [
        _box("pelvis", (0.10, 0.15, 0.10), (0.0, 0.0, 0.96), "trousers"),
        _box("torso", (0.11, 0.16, 0.20), (0.0, 0.0, 1.23), "shirt"),
        _rod("neck", "capsule", 0.05, (0.0, 0.0, 1.42), (0.0, 0.0, 1.52), "skin"),
        _ellipsoid("head", (0.095, 0.08, 0.115), (0.01, 0.0, 1.635), "skin"),
    ]
    for side, sy in (("left", 1.0), ("right", -1.0)):
        parts += [
            _rod(f"{side}_leg", "capsule", 0.09, (0.0, 0.09 * sy, 0.90), (0.0, 0.09 * sy, 0.10), "trousers"),
            _box(f"{side}_foot", (0.11, 0.045, 0.035), (0.04, 0.09 * sy, 0.035), "shoes"),
            _rod(f"{side}_arm", "capsule", 0.04, (0.0, 0.20 * sy, 1.40), (0.0, 0.20 * sy, 0.85), "shirt"),
            _box(f"{side}_hand", (0.04, 0.01, 0.05), (0.0, 0.20 * sy, 0.80), "skin"),
        ]
    return tuple(parts)


def _fan() -> tuple[Part, ...]:
    # A pedestal fan facing +x: round foot, pole, motor, round guard with a hub.
    return (
        _round("foot", 0.17, 0.15, 0.04, (0.0, 0.0, 0.0), "plastic_white"),
        _post("pole", 0.014, 0.04, 1.02, "metal"),
        _rod("motor", "cylinder", 0.065, (-0.14, 0.0, 1.06), (0.0, 0.0, 1.06), "plastic_white"),
        _round("guard", 0.23, 0.23, 0.10, (0.0, 0.0, 1.06), "plastic_white", axis=(1.0, 0.0, 0.0)),
        Part("hub", "sphere", "plastic_grey", size_m=(0.04,), pos_m=(0.10, 0.0, 1.06)),
    )


def _penguin() -> tuple[Part, ...]:
    # A 0.60 m toy: body, white belly, head, beak, flippers, feet. The back is a wide, shallow ellipsoid
    # (0.06 deep, 0.40 wide, 0.50 high): large and almost flat, as in paper 003, III-B.
    parts = [
        _blob("body", (0.16, 0.19, 0.24), (0.0, 0.0, 0.27), "penguin_black"),
        _blob("back", (0.06, 0.20, 0.25), (-0.11, 0.0, 0.28), "penguin_black"),
        _blob("belly", (0.06, 0.14, 0.18), (0.11, 0.0, 0.25), "penguin_white"),
        _blob("head", (0.12, 0.12, 0.10), (0.01, 0.0, 0.50), "penguin_black"),
        _ellipsoid("beak", (0.05, 0.025, 0.018), (0.15, 0.0, 0.49), "penguin_orange"),
    ]
    tilt = math.radians(15.0)  # flippers hang flared outwards
    for side, sy in (("left", 1.0), ("right", -1.0)):
        parts += [
            _ellipsoid(f"{side}_flipper", (0.03, 0.02, 0.13), (-0.01, 0.195 * sy, 0.30), "penguin_black",
                       zaxis=(0.0, _r(-math.sin(tilt) * sy), _r(math.cos(tilt)))),
            _ellipsoid(f"{side}_foot", (0.07, 0.045, 0.025), (0.09, 0.08 * sy, 0.025), "penguin_orange"),
            Part(f"{side}_eye", "sphere", "penguin_white", size_m=(0.015,), pos_m=(0.115, 0.045 * sy, 0.53)),
        ]
    return tuple(parts)


def _table_small() -> tuple[Part, ...]:
    parts = [_box("top", (0.35, 0.25, 0.015), (0.0, 0.0, 0.705), "wood")]
    for i, (sx, sy) in enumerate(((1, 1), (1, -1), (-1, 1), (-1, -1))):
        parts.append(_box(f"leg_{i}", (0.02, 0.02, 0.345), (0.31 * sx, 0.21 * sy, 0.345), "metal"))
    return tuple(parts)


def _lamp() -> tuple[Part, ...]:
    # A floor lamp: round base, pole, a shade widening downwards.
    return (
        _round("base", 0.15, 0.13, 0.03, (0.0, 0.0, 0.0), "steel"),
        _post("pole", 0.012, 0.03, 1.40, "metal"),
        _round("shade", 0.22, 0.14, 0.27, (0.0, 0.0, 1.35), "lamp_shade"),
    )


def _plant() -> tuple[Part, ...]:
    # A pot with a stem and four clumps of foliage, deliberately lopsided (no symmetry to exploit).
    return (
        _round("pot", 0.13, 0.17, 0.34, (0.0, 0.0, 0.0), "terracotta"),
        _post("stem", 0.02, 0.34, 0.50, "wood"),
        _ellipsoid("crown", (0.24, 0.24, 0.28), (0.0, 0.0, 0.78), "foliage"),
        _ellipsoid("clump_0", (0.16, 0.15, 0.18), (0.14, 0.10, 0.62), "foliage"),
        _ellipsoid("clump_1", (0.15, 0.16, 0.17), (-0.12, 0.13, 0.70), "foliage"),
        _ellipsoid("clump_2", (0.15, 0.15, 0.16), (0.02, -0.17, 0.66), "foliage"),
    )


def _suitcase() -> tuple[Part, ...]:
    # A check-in suitcase standing upright on two wheels and two feet; its large faces (0.45 x 0.66 m) face +-x.
    parts = [
        _box("shell", (0.13, 0.225, 0.33), (0.0, 0.0, 0.38), "suitcase"),
        _rod("handle", "capsule", 0.012, (0.0, -0.07, 0.735), (0.0, 0.07, 0.735), "plastic_black"),
        _box("handle_post_0", (0.012, 0.01, 0.015), (0.0, 0.07, 0.722), "plastic_black"),
        _box("handle_post_1", (0.012, 0.01, 0.015), (0.0, -0.07, 0.722), "plastic_black"),
    ]
    for i, sy in enumerate((1.0, -1.0)):
        parts.append(_rod(f"wheel_{i}", "cylinder", 0.03, (-0.09, 0.17 * sy - 0.012, 0.03),
                          (-0.09, 0.17 * sy + 0.012, 0.03), "plastic_black"))
        parts.append(_box(f"foot_{i}", (0.02, 0.03, 0.025), (0.09, 0.17 * sy, 0.025), "plastic_black"))
    return tuple(parts)


def _backpack() -> tuple[Part, ...]:
    # Standing on its base, straps at the back (-x), a front pocket (+x), a rounded top with a grab handle.
    parts = [
        _box("main", (0.085, 0.15, 0.17), (0.0, 0.0, 0.17), "fabric_red"),
        _rod("top", "capsule", 0.085, (0.0, -0.065, 0.34), (0.0, 0.065, 0.34), "fabric_red"),
        _box("pocket", (0.04, 0.11, 0.10), (0.115, 0.0, 0.13), "fabric_red"),
        _rod("grab_handle", "capsule", 0.01, (-0.02, -0.03, 0.43), (-0.02, 0.03, 0.43), "plastic_black"),
    ]
    for i, sy in enumerate((1.0, -1.0)):
        parts.append(_rod(f"strap_{i}", "capsule", 0.018, (-0.10, 0.08 * sy, 0.36), (-0.11, 0.10 * sy, 0.05),
                          "plastic_black"))
    return tuple(parts)


def _bottle_crate() -> tuple[Part, ...]:
    # An open 0.40 x 0.30 x 0.28 m crate with twelve bottles (4 x 3) whose necks stand out of it.
    parts = [
        _box("bottom", (0.20, 0.15, 0.01), (0.0, 0.0, 0.01), "crate_green"),
        _box("wall_front", (0.0075, 0.15, 0.13), (0.1925, 0.0, 0.15), "crate_green"),
        _box("wall_back", (0.0075, 0.15, 0.13), (-0.1925, 0.0, 0.15), "crate_green"),
        _box("wall_left", (0.185, 0.0075, 0.13), (0.0, 0.1425, 0.15), "crate_green"),
        _box("wall_right", (0.185, 0.0075, 0.13), (0.0, -0.1425, 0.15), "crate_green"),
    ]
    for i, x in enumerate((-0.1425, -0.0475, 0.0475, 0.1425)):
        for j, y in enumerate((-0.09, 0.0, 0.09)):
            parts.append(_post(f"bottle_{i}{j}", 0.032, 0.02, 0.19, "glass_brown", (x, y)))
            parts.append(_rod(f"neck_{i}{j}", "capsule", 0.013, (x, y, 0.19), (x, y, 0.285), "glass_brown"))
    return tuple(parts)


def _printer() -> tuple[Part, ...]:
    # A desktop laser printer on the floor: body, scanner lid, a paper drawer and an output tray at the front (+x).
    return (
        _box("body", (0.22, 0.24, 0.16), (0.0, 0.0, 0.16), "plastic_white"),
        _box("lid", (0.22, 0.24, 0.03), (0.0, 0.0, 0.35), "plastic_grey"),
        _box("drawer", (0.04, 0.19, 0.04), (0.25, 0.0, 0.07), "plastic_grey"),
        _box("output_tray", (0.08, 0.17, 0.005), (0.24, 0.0, 0.22), "plastic_dark"),
    )


def _coat_stand() -> tuple[Part, ...]:
    # Three splayed feet under a pole with four hooks (offset 45 deg from the feet) and a knob.
    parts = [
        _post("pole", 0.02, 0.10, 1.74, "wood"),
        Part("knob", "sphere", "wood", size_m=(0.035,), pos_m=(0.0, 0.0, 1.76)),
    ]
    for k in range(3):
        parts.append(_rod(f"foot_{k}", "capsule", 0.02, (0.0, 0.0, 0.30), _polar(0.30, 120.0 * k, 0.02), "wood"))
    for k in range(4):
        angle = 45.0 + 90.0 * k
        parts.append(_rod(f"hook_{k}", "capsule", 0.012, _polar(0.02, angle, 1.60), _polar(0.13, angle, 1.68),
                          "metal_dark"))
    return tuple(parts)


def _bin_bag() -> tuple[Part, ...]:
    # A full black bin bag slumped flat on the floor, tied at the top: pairs with the penguin's back.
    return (
        _blob("sack", (0.27, 0.25, 0.30), (0.0, 0.0, 0.22), "bin_bag", cut_z_m=-0.22),
        _blob("shoulder", (0.21, 0.20, 0.17), (0.02, 0.01, 0.47), "bin_bag"),
        _ellipsoid("neck", (0.05, 0.05, 0.06), (0.02, 0.01, 0.66), "bin_bag"),
        _ellipsoid("knot_0", (0.06, 0.025, 0.015), (0.05, 0.01, 0.72), "bin_bag", zaxis=(0.0, 0.5, 0.866)),
        _ellipsoid("knot_1", (0.06, 0.025, 0.015), (-0.01, 0.01, 0.72), "bin_bag", zaxis=(0.0, -0.5, 0.866)),
    )


@dataclass(frozen=True, slots=True)
class ObjectKind:
    """One kind of object: its name (the API), a one-line description, its height and footprint radius about the
    object origin (metres), and the builder that returns its parts in the object frame."""

    name: str
    doc: str
    height_m: float
    footprint_radius_m: float
    builder: Callable[[], tuple[Part, ...]]

    def parts(self) -> tuple[Part, ...]:
        parts = self.builder()
        names = [p.name for p in parts]
        if not parts or len(set(names)) != len(names):
            raise ValueError(f"object kind {self.name!r}: parts must be unique and at least one: {names}")
        return parts


_KINDS = (
    ObjectKind("monitor", "flat screen on a desk stand, thin flat back", 0.48, 0.31, _monitor),
    ObjectKind("box_small", "carton about 0.3 m on a side", 0.302, 0.22, _box_small),
    ObjectKind("box_medium", "long low carton 0.60 x 0.30 x 0.32 m; its ends look like box_small", 0.322, 0.34,
               _box_medium),
    ObjectKind("box_large", "tall deep carton 0.55 x 0.75 x 0.85 m", 0.852, 0.47, _box_large),
    ObjectKind("chair", "wooden chair: four legs, seat, backrest", 0.87, 0.30, _chair),
    ObjectKind("office_chair", "five-leg star base on casters, column, seat, backrest", 1.05, 0.36, _office_chair),
    ObjectKind("trash_can", "round lidded bin: rotationally symmetric, every view alike", 0.44, 0.19, _trash_can),
    ObjectKind("trash_can_square", "square bin: the same every 90 deg", 0.46, 0.23, _trash_can_square),
    ObjectKind("person", "a 1.75 m adult standing, arms down", 1.75, 0.25, _person),
    ObjectKind("fan", "pedestal fan: round head on a pole on a round foot", 1.29, 0.26, _fan),
    ObjectKind("penguin", "0.6 m toy penguin of ellipsoids; large, almost flat back", 0.60, 0.24, _penguin),
    ObjectKind("table_small", "small table 0.70 x 0.50 m, four legs", 0.72, 0.44, _table_small),
    ObjectKind("lamp", "floor lamp: base, pole, shade", 1.62, 0.23, _lamp),
    ObjectKind("plant", "potted plant: pot, stem and four clumps of foliage", 1.06, 0.34, _plant),
    ObjectKind("suitcase", "upright check-in suitcase with a carry handle; large flat faces", 0.747, 0.27, _suitcase),
    ObjectKind("backpack", "backpack standing on its base, straps behind", 0.44, 0.20, _backpack),
    ObjectKind("bottle_crate", "open crate of twelve bottles", 0.298, 0.26, _bottle_crate),
    ObjectKind("printer", "desktop printer with paper drawer and output tray", 0.38, 0.37, _printer),
    ObjectKind("coat_stand", "pole with four hooks on a three-legged foot", 1.795, 0.33, _coat_stand),
    ObjectKind("bin_bag", "full black bin bag, tied; shares views with the penguin's back", 0.74, 0.28, _bin_bag),
)

OBJECT_KINDS: Mapping[str, ObjectKind] = MappingProxyType({k.name: k for k in _KINDS})


# ---------------------------------------------------------------------------------------------- placement


@dataclass(frozen=True, slots=True)
class ObjectPlacement:
    """One object in a scene: its instance name, its kind, where its origin stands on the floor, and its heading
    (the object's +x axis, degrees counter-clockwise from the world's +x)."""

    instance: str
    kind: str
    x_m: float
    y_m: float
    yaw_deg: float = 0.0

    def __post_init__(self) -> None:
        if not _INSTANCE_RE.match(self.instance):
            raise ValueError(f"object instance name {self.instance!r} must match {_INSTANCE_RE.pattern}")
        if not all(math.isfinite(v) for v in (self.x_m, self.y_m, self.yaw_deg)):
            raise ValueError(f"object {self.instance!r}: pose must be finite, got {(self.x_m, self.y_m, self.yaw_deg)}")


def body_name(instance: str) -> str:
    """Compiled-model name of an object's body: `object.<instance>`."""
    return f"{PREFIX}{SEP}{instance}"


def geom_name(instance: str, part: str) -> str:
    """Compiled-model name of one geom of an object: `object.<instance>.<part>`."""
    return f"{PREFIX}{SEP}{instance}{SEP}{part}"


def object_of_body(body_name: str) -> str | None:
    """The object instance a body is, or None: `object.chair_1` -> "chair_1"."""
    pieces = body_name.split(SEP)
    if len(pieces) == 2 and pieces[0] == PREFIX and _INSTANCE_RE.match(pieces[1]):
        return pieces[1]
    return None


def _material(root: mjcf.RootElement, name: str) -> mjcf.Element:
    """The scene's copy of a catalogue material, added once per model (names are namespaced: no clash with the
    scene's own assets)."""
    element = root.find("material", f"{PREFIX}_material{SEP}{name}")
    if element is not None:
        return element
    spec = MATERIALS[name]
    texture = None
    if spec.texture is not None:
        texture = root.find("texture", f"{PREFIX}_texture{SEP}{spec.texture}")
        if texture is None:
            texture = root.asset.add("texture", name=f"{PREFIX}_texture{SEP}{spec.texture}", type="cube",
                                     file=str(scenes_dir() / "textures" / f"{spec.texture}.png"))
    return root.asset.add("material", name=f"{PREFIX}_material{SEP}{name}", rgba=list(spec.rgba), texture=texture,
                          specular=spec.specular, shininess=spec.shininess)


def _mesh(root: mjcf.RootElement, kind: str, part: Part) -> mjcf.Element:
    """The mesh asset of one part of a kind, added once per model and shared by all instances of the kind."""
    name = f"{PREFIX}_mesh{SEP}{kind}{SEP}{part.name}"
    element = root.find("mesh", name)
    if element is None:
        element = root.asset.add("mesh", name=name, vertex=list(part.mesh.vertices_m), face=list(part.mesh.faces))
    return element


def _add_object(root: mjcf.RootElement, placement: ObjectPlacement, kind: ObjectKind) -> None:
    half_yaw = 0.5 * math.radians(placement.yaw_deg)
    # A quaternion, not euler: it means the same whatever the scene's <compiler angle>.
    body = root.worldbody.add("body", name=body_name(placement.instance), pos=[placement.x_m, placement.y_m, 0.0],
                              quat=[math.cos(half_yaw), 0.0, 0.0, math.sin(half_yaw)])
    for part in kind.parts():
        # Explicit group 0 and contype = conaffinity = 1, whatever the scene's defaults: seen by every sensor and
        # collidable, like the scenes' static class.
        attrs: dict = dict(name=geom_name(placement.instance, part.name), type=part.type,
                           material=_material(root, part.material), group=0, contype=1, conaffinity=1)
        if part.mesh is not None:
            attrs["mesh"] = _mesh(root, kind.name, part)
        else:
            attrs["size"] = list(part.size_m)
        if part.fromto_m is not None:
            attrs["fromto"] = list(part.fromto_m)
        else:
            attrs["pos"] = list(part.pos_m)
            if part.xyaxes is not None:
                attrs["xyaxes"] = list(part.xyaxes)
            if part.zaxis is not None:
                attrs["zaxis"] = list(part.zaxis)
        body.add("geom", **attrs)


def add_objects(placements: Sequence[ObjectPlacement], *,
                catalogue: Mapping[str, ObjectKind] = OBJECT_KINDS) -> Callable[[mjcf.RootElement], None]:
    """An MJCF edit (for `World.build(config, edit=[...])`) that adds one static body per placement.

    Raises ValueError, naming it, for a kind the catalogue does not hold or an instance name used twice; both are
    checked here, before any world is built.
    """
    placements = tuple(placements)
    for p in placements:
        if p.kind not in catalogue:
            raise ValueError(f"object {p.instance!r}: unknown kind {p.kind!r}; known kinds: {list(catalogue)}")
    names = [p.instance for p in placements]
    duplicates = sorted({n for n in names if names.count(n) > 1})
    if duplicates:
        raise ValueError(f"object instance names must be unique; used more than once: {duplicates}")

    def edit(root: mjcf.RootElement) -> None:
        for p in placements:
            _add_object(root, p, catalogue[p.kind])

    return edit


# ---------------------------------------------------------------------------------------------- fingerprints


def kind_signature(kind: str, *, catalogue: Mapping[str, ObjectKind] = OBJECT_KINDS) -> str:
    """A deterministic text of a kind's geometry: the MJCF of a model holding only that object, at the origin.

    Texture files appear under their content hash, so a changed texture changes the signature too.
    """
    if kind not in catalogue:
        raise ValueError(f"unknown object kind {kind!r}; known kinds: {list(catalogue)}")
    return _signature(catalogue[kind])


@functools.lru_cache(maxsize=64)
def _signature(kind: ObjectKind) -> str:
    # Cached per ObjectKind value (its builder included): builders are pure, and the mesh kinds take 50-90 ms.
    root = mjcf.RootElement(model=f"{PREFIX}_{kind.name}")
    add_objects([ObjectPlacement(kind.name, kind.name, 0.0, 0.0, 0.0)], catalogue={kind.name: kind})(root)
    return root.to_xml_string(pretty_print=False)


def object_set_hash(kinds: Iterable[str], *, catalogue: Mapping[str, ObjectKind] = OBJECT_KINDS) -> str:
    """sha256 (hex) of the kinds' names and signatures, in the order given: the fingerprint a view database stores
    and checks before use."""
    digest = hashlib.sha256(b"rigbench.sim.objects/1\n")
    for kind in kinds:
        signature = kind_signature(kind, catalogue=catalogue)
        # Length-prefixed, so no two different lists of (name, signature) can give the same byte stream.
        for text in (kind, signature):
            data = text.encode()
            digest.update(len(data).to_bytes(8, "little") + data)
    return digest.hexdigest()
