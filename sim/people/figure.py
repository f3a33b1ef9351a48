"""A person built from primitives, its MJCF, and its forward kinematics.

Six rigid parts, each a mocap body (kinematic: MuJoCo moves nothing, we write poses): the trunk (pelvis, torso,
neck and head as one), one capsule per arm (the left arm carries its hand), one capsule per leg with its foot,
and the right palm as its own body so it can leave the arm to cover a lens or carry things. Geoms never collide
(contype = conaffinity = 0: a person never pushes the robot) and are in group 0, so sensor cameras, depth and
range sensors all see them.

The person frame P: origin on the floor below the hip centre, x forward, y left, z up. Proportions are those of
a 1.75 m adult (shoulder joints 0.40 m apart, 0.48 m across the arms) scaled to the configured height.

Names: dm_control reserves '/' for its own scoping and MuJoCo wants mocap bodies as direct children of the world,
so a part cannot be called person/<name>/<part> (that would need nested attachment frames). Parts are
`person.<name>.<part>` instead; `body_name` and `person_of_body` are the one place that knows it.
"""

from __future__ import annotations

import math
import zlib
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import cv2
import numpy as np
import numpy.typing as npt
from dm_control import mjcf

from rigbench.sim.people import quat as Q
from rigbench.sim.people.script import Clothing, CoverLens, PeopleError, PersonConfig

PREFIX = "person"
SEP = "."
PARTS = ("body", "left_arm", "right_arm", "left_leg", "right_leg", "hand")
BODY, LEFT_ARM, RIGHT_ARM, LEFT_LEG, RIGHT_LEG, HAND = range(6)

SHOE_RGBA = (0.12, 0.10, 0.10, 1.0)
REFERENCE_HEIGHT_M = 1.75

# With a lens to cover, the near clip plane (znear x model extent) must lie closer than the palm. MuJoCo's default
# znear 0.01 puts it at 0.1 m in a 10 m scene; 0.001 puts it at 1 cm there, and costs depth resolution only far
# away (about 0.5 mm at 10 m with a 24-bit depth buffer), far below any sensor noise we model.
COVER_ZNEAR = 0.001


def body_name(person: str, part: str) -> str:
    """Compiled-model name of one part of a person: `person.<name>.<part>`."""
    return f"{PREFIX}{SEP}{person}{SEP}{part}"


def person_of_body(name: str) -> str | None:
    """The person a body belongs to, or None: `person.alice.hand` -> "alice"."""
    pieces = name.split(SEP)
    if len(pieces) == 3 and pieces[0] == PREFIX and pieces[2] in PARTS:
        return pieces[1]
    return None


@dataclass(frozen=True, slots=True)
class Figure:
    """Dimensions of one person in metres (the 1.75 m reference scaled by `scale`)."""

    scale: float

    @classmethod
    def for_height(cls, height_m: float) -> "Figure":
        return cls(height_m / REFERENCE_HEIGHT_M)

    # Reference dimensions; every one is multiplied by `scale` through the properties below.
    _HIP_HEIGHT = 0.90  # hip joints above the floor, standing
    _HIP_HALF_WIDTH = 0.09
    _LEG_LENGTH = 0.80  # capsule segment, hip joint to ankle
    _LEG_RADIUS = 0.09  # trouser legs at the thigh (57 cm round): they touch when standing (hips 0.18 m apart)
    _FOOT_CENTRE = (0.04, -0.865)  # (x, z) in the leg frame
    _FOOT_HALF = (0.11, 0.045, 0.035)  # the sole is at z = -0.90: on the floor when standing
    _SHOULDER_ABOVE_HIP = 0.50
    _SHOULDER_HALF_WIDTH = 0.20
    _ARM_LENGTH = 0.55  # shoulder joint to wrist
    _ARM_RADIUS = 0.04
    _PALM_HALF = (0.04, 0.01, 0.05)  # (width, thickness, length) in the arm frame: a 0.10 x 0.08 x 0.02 m palm

    @property
    def hip_height_m(self) -> float:
        return self._HIP_HEIGHT * self.scale

    @property
    def hip_half_width_m(self) -> float:
        return self._HIP_HALF_WIDTH * self.scale

    @property
    def leg_length_m(self) -> float:
        return self._LEG_LENGTH * self.scale

    @property
    def leg_radius_m(self) -> float:
        return self._LEG_RADIUS * self.scale

    @property
    def foot_centre_xz_m(self) -> tuple[float, float]:
        return (self._FOOT_CENTRE[0] * self.scale, self._FOOT_CENTRE[1] * self.scale)

    @property
    def foot_half_m(self) -> tuple[float, float, float]:
        return tuple(v * self.scale for v in self._FOOT_HALF)  # type: ignore[return-value]

    @property
    def shoulder_above_hip_m(self) -> float:
        return self._SHOULDER_ABOVE_HIP * self.scale

    @property
    def shoulder_half_width_m(self) -> float:
        return self._SHOULDER_HALF_WIDTH * self.scale

    @property
    def arm_length_m(self) -> float:
        return self._ARM_LENGTH * self.scale

    @property
    def arm_radius_m(self) -> float:
        return self._ARM_RADIUS * self.scale

    @property
    def palm_half_m(self) -> tuple[float, float, float]:
        return tuple(v * self.scale for v in self._PALM_HALF)  # type: ignore[return-value]

    @property
    def hand_offset_m(self) -> float:
        """Shoulder joint to palm centre, along the arm."""
        return self.arm_length_m + self.palm_half_m[2]

    def trunk_geoms(self) -> list[dict]:
        """Geoms of the trunk body, in its frame (origin between the hip joints)."""
        s = self.scale
        return [
            dict(piece="pelvis", type="box", pos=(0, 0, 0.06 * s), size=(0.10 * s, 0.15 * s, 0.10 * s),
                 colour="trousers"),
            dict(piece="torso", type="box", pos=(0, 0, 0.33 * s), size=(0.11 * s, 0.16 * s, 0.20 * s), colour="shirt"),
            dict(piece="neck", type="capsule", fromto=(0, 0, 0.52 * s, 0, 0, 0.62 * s), size=(0.05 * s,),
                 colour="skin"),
            # The head's top is at 0.735 + 0.115 = 0.85 above the hips: the person is exactly height_m tall.
            dict(piece="head", type="ellipsoid", pos=(0.01 * s, 0, 0.735 * s), size=(0.095 * s, 0.08 * s, 0.115 * s),
                 colour="skin"),
        ]

    def leg_lowest_z_m(self, pitch_rad: float) -> float:
        """Lowest point of a leg (capsule or foot) below its hip joint when pitched forward by `pitch_rad`. Negative."""
        c, s = math.cos(pitch_rad), math.sin(pitch_rad)
        capsule = -self.leg_length_m * c - self.leg_radius_m
        fx, fz = self.foot_centre_xz_m
        hx, _, hz = self.foot_half_m
        foot = fx * s + fz * c - (hx * abs(s) + hz * abs(c))
        return min(capsule, foot)

    def hip_above_floor_m(self, leg_pitch_rad: tuple[float, float]) -> float:
        """Height of the hip joints above the lower foot's sole: the trunk drops so that the lower leg just touches the
        floor (pose_parts)."""
        return -min(self.leg_lowest_z_m(leg_pitch_rad[0]), self.leg_lowest_z_m(leg_pitch_rad[1]))

    def seat_clearance_m(self, tilt_rad: float) -> float:
        """How far the trunk reaches below the hip joints when tipped backwards by `tilt_rad` (0 upright, pi/2 lying
        on the back): the lower back corner of the pelvis or of the torso box (trunk_geoms). A person sitting or
        lying on a seat has their hips this far above it."""
        s = self.scale
        st, ct = math.sin(tilt_rad), math.cos(tilt_rad)
        # Pelvis: x in [-0.10, 0.10], z in [-0.04, 0.16]; torso: x in [-0.11, 0.11], z in [0.13, 0.53] (times scale).
        return s * max(0.10 * st + 0.04 * ct, 0.11 * st - 0.13 * ct)

    def fall_lift_m(self, fall_rad: float) -> float:
        """How far the person frame rises so that nothing goes below the floor when tipped backwards by `fall_rad`."""
        if fall_rad <= 0.0:
            return 0.0
        s = self.scale
        # Extreme points (x, z) of the standing figure in P; tipping backwards maps z to x sin(a) + z cos(a).
        points = ((-0.07, 0.0), (0.15, 0.0), (-0.10, 0.86), (-0.11, 1.03), (-0.11, 1.43), (-0.085, 1.635),
                  (0.01, 1.75), (-0.04, 0.85))
        sa, ca = math.sin(fall_rad), math.cos(fall_rad)
        lowest = min(x * sa + z * ca for x, z in points) * s
        return max(0.0, -lowest)


def shoulder_offset(fig: Figure, lean_rad: float) -> Q.Vec:
    """(x, 0, z) of the shoulder joints from the hip centre, trunk bent forward by `lean_rad`."""
    h = fig.shoulder_above_hip_m
    return (h * math.sin(lean_rad), 0.0, h * math.cos(lean_rad))


def reach_lean_rad(fig: Figure, hip_z_m: float, target_p: Q.Vec, *, lean_range_rad: tuple[float, float]) -> float:
    """The trunk lean that puts the right palm centre (straight arm) on `target_p` (person frame), or as close as
    the lean range allows; among equally good leans, the most upright one. The palm faces the lens, so the arm's
    rounded tip meets the back of the palm."""
    reach = fig.arm_length_m + fig.arm_radius_m + fig.palm_half_m[1]
    h = fig.shoulder_above_hip_m
    dy = target_p[1] + fig.shoulder_half_width_m
    tx, tz = target_p[0], target_p[2] - hip_z_m
    lo, hi = lean_range_rad

    def error(lean: float) -> float:
        sx, _, sz = shoulder_offset(fig, lean)
        return abs(math.sqrt((tx - sx) ** 2 + dy * dy + (tz - sz) ** 2) - reach)

    # |target - shoulder(lean)| = reach  <=>  tx sin(lean) + tz cos(lean) = c  <=>  rho cos(lean - phi) = c.
    rho, phi = math.hypot(tx, tz), math.atan2(tx, tz)
    c = (tx * tx + tz * tz + h * h + dy * dy - reach * reach) / (2.0 * h)
    candidates = [lo, 0.0, hi]
    if rho > 1e-9:
        ratio = c / rho
        if ratio >= 1.0:  # out of reach at any lean: bend towards it
            candidates.append(phi)
        elif ratio > -1.0:
            a = math.acos(ratio)
            candidates += [phi - a, phi + a]
    candidates = [min(hi, max(lo, v)) for v in candidates]
    # Best to the centimetre, then the most upright.
    return min(candidates, key=lambda v: (round(error(v), 2), abs(v)))


def pose_parts(fig: Figure, x_m: float, y_m: float, yaw_rad: float, *, leg_pitch_rad: tuple[float, float] = (0.0, 0.0),
               arm_pitch_rad: tuple[float, float] = (0.0, 0.0), arm_abduct_rad: tuple[float, float] = (0.0, 0.0),
               fall_rad: float = 0.0, lean_rad: float = 0.0,
               origin_z_m: float | None = None) -> list[tuple[Q.Vec, Q.Quat]]:
    """World (position, quat_wxyz) of every part, in PARTS order, for joint angles given as (left, right).

    Pitch is forward swing about the hip / shoulder; abduction lifts an arm out to the side (pi = straight up);
    lean bends the trunk (with the arms) forward about the hip joints. The trunk drops so that the lower foot just
    touches the floor: with both legs at +-theta that is the compass gait's hip bob, so feet neither float nor sink
    while walking. The person frame's origin is at (x_m, y_m, origin_z_m); by default origin_z_m is the fall's lift
    (nothing below the floor), a bench's seat raises it.
    """
    hip_z = fig.hip_above_floor_m(leg_pitch_rad)
    q_world_p = Q.mul(Q.about_z(yaw_rad), Q.about_y(-fall_rad)) if fall_rad else Q.about_z(yaw_rad)
    origin = (x_m, y_m, fig.fall_lift_m(fall_rad) if origin_z_m is None else origin_z_m)

    def to_world(p: Q.Vec, q: Q.Quat) -> tuple[Q.Vec, Q.Quat]:
        r = Q.rotate(q_world_p, p)
        return (origin[0] + r[0], origin[1] + r[1], origin[2] + r[2]), Q.mul(q_world_p, q)

    hw, sw = fig.hip_half_width_m, fig.shoulder_half_width_m
    # Rotating about y by -theta swings the limb's -z axis forward (+x); about x by +a lifts it towards +y.
    q_arm_l = Q.mul(Q.about_x(arm_abduct_rad[0]), Q.about_y(-arm_pitch_rad[0]))
    q_arm_r = Q.mul(Q.about_x(-arm_abduct_rad[1]), Q.about_y(-arm_pitch_rad[1]))
    q_trunk = Q.about_y(lean_rad) if lean_rad else Q.IDENTITY  # +lean tips the trunk's +z towards +x
    sx, _, sz = shoulder_offset(fig, lean_rad)
    q_arm_l, q_arm_r = Q.mul(q_trunk, q_arm_l), Q.mul(q_trunk, q_arm_r)
    hand_p = Q.rotate(q_arm_r, (0.0, 0.0, -fig.hand_offset_m))
    parts = [
        ((0.0, 0.0, hip_z), q_trunk),
        ((sx, sw, hip_z + sz), q_arm_l),
        ((sx, -sw, hip_z + sz), q_arm_r),
        ((0.0, hw, hip_z), Q.about_y(-leg_pitch_rad[0])),
        ((0.0, -hw, hip_z), Q.about_y(-leg_pitch_rad[1])),
        ((sx + hand_p[0], -sw + hand_p[1], hip_z + sz + hand_p[2]), q_arm_r),
    ]
    return [to_world(p, q) for p, q in parts]


# -- clothing patterns ------------------------------------------------------------------------------------------
# MuJoCo (measured on 4.0.1) maps a 2d texture on a primitive with texuniform="false" through the primitive's own
# texture coordinates: every face of a box shows the whole image once, stretched to the face (image x along the
# face's horizontal for the upright faces), and a capsule shows it once around its circumference (image x) and once
# along its length (image y). So each garment piece gets its own image whose cell count matches that piece's size:
# cells come out scale_m wide on the front of the trunk and on the limbs (the side faces of the pelvis and torso show
# the same grid, squeezed to their depth). The images are made here, in memory, and reach MuJoCo as mjcf assets:
# nothing is downloaded or committed.
CELL_PX = 16  # texels per pattern cell, so that a cell 0.25 m from a 247 px lens (about 50 px) is not blurred
MAX_TEXTURE_PX = 1024
NOISE_SEED = 20_250_113  # with the person's name and the piece: two people in noise wear different noise


def _cell_counts(spec: dict, scale_m: float) -> tuple[int, int]:
    """(columns, rows) of pattern cells on one garment piece for its texture mapping (see above)."""
    if spec["type"] == "box":
        _, half_w, half_h = spec["size"]  # the front face: width along the person's y, height along z
        across, along = 2.0 * half_w, 2.0 * half_h
    else:  # a capsule: around, and along including its caps
        radius = spec["size"][0]
        f = spec["fromto"]
        across = 2.0 * math.pi * radius
        along = math.dist(f[:3], f[3:]) + 2.0 * radius
    return max(1, round(across / scale_m)), max(1, round(along / scale_m))


def garment_image(clothing: Clothing, rgba: tuple, cells: tuple[int, int],
                  rng: np.random.Generator) -> npt.NDArray[np.uint8]:
    """(H, W, 3) RGB texture of one garment piece: `cells` (columns, rows) of the pattern in the garment's colour
    `rgba` and clothing.pattern_rgba."""
    cols, rows = cells
    px = max(1, min(CELL_PX, MAX_TEXTURE_PX // max(cols, rows)))
    r, c = np.mgrid[0:rows, 0:cols]
    if clothing.pattern == "checker":
        mix = ((r + c) % 2).astype(np.float64)
    elif clothing.pattern == "stripes":
        mix = (r % 2).astype(np.float64)
    elif clothing.pattern == "noise":
        mix = rng.uniform(0.0, 1.0, (rows, cols))
    else:
        raise PeopleError(f"no texture for the pattern {clothing.pattern!r}")
    base, other = np.asarray(rgba[:3], np.float64), np.asarray(clothing.pattern_rgba[:3], np.float64)
    cells_rgb = base + mix[..., None] * (other - base)
    image = np.repeat(np.repeat(cells_rgb, px, axis=0), px, axis=1)
    return np.round(image * 255.0).astype(np.uint8)


def _garment_material(root: mjcf.RootElement, prefix: str, spec: dict, config: PersonConfig, rgba: tuple,
                      index: int) -> mjcf.Element:
    """A texture and material of this person's own for one garment piece."""
    clothing = config.clothing
    rng = np.random.default_rng([NOISE_SEED, zlib.crc32(config.name.encode()), index])
    image = garment_image(clothing, rgba, _cell_counts(spec, clothing.scale_m), rng)
    ok, png = cv2.imencode(".png", image[..., ::-1])  # cv2 writes BGR
    if not ok:
        raise PeopleError(f"could not encode the texture of {prefix}")
    name = f"{prefix}{SEP}{spec['piece']}"
    texture = root.asset.add("texture", name=name, type="2d", file=mjcf.Asset(png.tobytes(), ".png"))
    # The colours are in the texture; the material is white (alpha from the garment) so that it does not tint them.
    return root.asset.add("material", name=name, texture=texture, texuniform="false",
                          rgba=[1.0, 1.0, 1.0, float(rgba[3])])


def _add_geom(body: mjcf.Element, prefix: str, spec: dict, colours: dict[str, tuple],
              material: mjcf.Element | None = None) -> None:
    kwargs = {k: list(v) if isinstance(v, tuple) else v for k, v in spec.items() if k not in ("piece", "colour")}
    # Kinematic and visible: group 0 like the scene, never in contact with anything. A patterned piece takes its
    # colour from its material (a geom's own rgba would override the material's).
    look = {"material": material} if material is not None else {"rgba": list(colours[spec["colour"]])}
    body.add("geom", name=f"{prefix}{SEP}{spec['piece']}", group=0, contype=0, conaffinity=0, **look, **kwargs)


def _add_person(root: mjcf.RootElement, config: PersonConfig) -> None:
    fig = Figure.for_height(config.height_m)
    colours = {"skin": config.skin_rgba, "shirt": config.shirt_rgba, "trousers": config.trousers_rgba,
               "shoes": SHOE_RGBA}
    patterned = config.clothing.pattern != "plain"
    poses = pose_parts(fig, config.start_xy_m[0], config.start_xy_m[1], math.radians(config.start_yaw_deg))
    pieces: dict[str, list[dict]] = {
        "body": fig.trunk_geoms(),
        "left_arm": [dict(piece="arm", type="capsule", fromto=(0, 0, 0, 0, 0, -fig.arm_length_m),
                          size=(fig.arm_radius_m,), colour="shirt"),
                     dict(piece="hand", type="box", pos=(0, 0, -fig.hand_offset_m), size=fig.palm_half_m,
                          colour="skin")],
        "right_arm": [dict(piece="arm", type="capsule", fromto=(0, 0, 0, 0, 0, -fig.arm_length_m),
                           size=(fig.arm_radius_m,), colour="shirt")],
        "hand": [dict(piece="palm", type="box", pos=(0, 0, 0), size=fig.palm_half_m, colour="skin")],
    }
    fx, fz = fig.foot_centre_xz_m
    for leg in ("left_leg", "right_leg"):
        pieces[leg] = [dict(piece="leg", type="capsule", fromto=(0, 0, 0, 0, 0, -fig.leg_length_m),
                            size=(fig.leg_radius_m,), colour="trousers"),
                       dict(piece="foot", type="box", pos=(fx, 0, fz), size=fig.foot_half_m, colour="shoes")]
    index = 0
    for part, (pos, quat) in zip(PARTS, poses):
        name = body_name(config.name, part)
        body = root.worldbody.add("body", name=name, mocap="true", pos=list(pos), quat=list(quat))
        for spec in pieces[part]:
            material = None
            if patterned and spec["colour"] in ("shirt", "trousers"):
                material = _garment_material(root, name, spec, config, colours[spec["colour"]], index)
                index += 1
            _add_geom(body, name, spec, colours, material)
        if part == "body" and config.eye_chart:
            _add_eye_chart(root, body, fig)


def chart_geom(person: str, side: str) -> str:
    """Compiled-model name of one of a person's eye-chart boards, side "left" or "right"."""
    return f"{body_name(person, 'body')}{SEP}chart_{side}"


def _add_eye_chart(root: mjcf.RootElement, body: mjcf.Element, fig: Figure) -> None:
    """Two boards on the trunk, at the torso's height just outside the swinging arms, their faces towards the
    sides. Each face of a box shows the whole texture (see the clothing patterns above); a reader tells which way
    it runs on the face it sees (the far side shows it mirrored)."""
    from rigbench.sim.people.eye_chart import BOARD_HALF_THICKNESS_M, CHART_HALF_M, chart_image

    if root.asset.find("texture", "eye_chart") is None:
        ok, png = cv2.imencode(".png", np.ascontiguousarray(chart_image()[..., ::-1]))
        if not ok:
            raise PeopleError("could not encode the eye chart's texture")
        texture = root.asset.add("texture", name="eye_chart", type="2d", file=mjcf.Asset(png.tobytes(), ".png"))
        root.asset.add("material", name="eye_chart", texture=texture, texuniform="false", rgba=[1, 1, 1, 1])
    half_u, half_v = CHART_HALF_M
    offset = fig.shoulder_half_width_m + fig.arm_radius_m + 0.03
    for side, sign in (("left", 1.0), ("right", -1.0)):
        body.add("geom", name=f"{body.name}{SEP}chart_{side}", type="box",
                 size=[half_u, BOARD_HALF_THICKNESS_M, half_v], pos=[0.0, sign * offset, 0.33 * fig.scale],
                 material="eye_chart", group=0, contype=0, conaffinity=0)


def attach_people(configs: Sequence[PersonConfig]) -> Callable[[mjcf.RootElement], None]:
    """An MJCF edit (for `World.build(config, edit=[...])`) that adds every person, standing at their start pose.

    When any script covers a lens it also lowers `<visual><map znear>` to COVER_ZNEAR, so that the palm held a few
    centimetres in front of a lens is not cut away by the near clip plane.
    """
    configs = tuple(configs)
    names = [c.name for c in configs]
    duplicates = sorted({n for n in names if names.count(n) > 1})
    if duplicates:
        raise PeopleError(f"person names must be unique; used more than once: {duplicates}")
    covers = any(isinstance(a, CoverLens) for c in configs for a in c.actions)

    def edit(root: mjcf.RootElement) -> None:
        for config in configs:
            _add_person(root, config)
        if covers:
            current = root.visual.map.znear
            root.visual.map.znear = COVER_ZNEAR if current is None else min(float(current), COVER_ZNEAR)

    return edit
