"""The camera-selection part of a scenario file: the `selection` and `oracle` sections, and what they resolve to.

A scenario names the method by a registered name (SELECTION_METHODS) or by an import path `package.module:callable`;
either way it is built as `factory(**params)` and must follow `rigbench.algorithms.camera_selection.SelectionPolicy`.
Everything here is light (pydantic, no simulator): the loader validates with it before anything is built.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, Field

from rigbench.scenarios.cameras import camera_rates, resolve_camera
from rigbench.scenarios.errors import ScenarioError
from rigbench.scenarios.families.base import LoadOptions, Section
from rigbench.scenarios.spec import Bool, Float, Int, ScenarioSpec
from rigbench.scenarios.families.camera_selection.metrics import SwitchParams
from rigbench.sim.assets import scenes_dir

DEFAULT_WINDOW_S = 2.0
_SWITCH = SwitchParams()  # the switching metrics' defaults: the oracle section below starts from them

SELECTION_METHODS = {
    "velocity_map": "rigbench.algorithms.camera_selection:VelocityMapSelector",  # paper 000
    "feature_lifetime": "rigbench.algorithms.camera_selection:FeatureLifetimeSelector",  # paper 001
    "keep_main": "rigbench.algorithms.camera_selection:KeepMain",
    "most_features": "rigbench.algorithms.camera_selection:MostFeatures",
    "motion_energy": "rigbench.algorithms.camera_selection:MotionEnergy",
}


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class SelectionSpec(_Strict):
    """The camera-selection method: a registered name (SELECTION_METHODS) or an import path `pkg.module:callable`."""

    method: str = "velocity_map"
    params: dict[str, Any] = Field(default_factory=dict)
    cameras: tuple[str, ...] | None = Field(None, description="sensor names or rig units; default: every rig unit "
                                            "(its left camera), else every scene camera")
    main_camera: str = "front"

    @property
    def import_path(self) -> str:
        return SELECTION_METHODS.get(self.method, self.method)


class OracleSpec(_Strict):
    """How ground truth ranks the cameras (oracle_localisation.py, metrics.py and oracle_segments.py define it).

    The oracle's windows are the scenario's, never the method's: a method with a longer window must not be judged by
    a slower oracle."""

    v_min_px: Float = Field(1.0, gt=0, le=100, description="camera_switch: px/frame at paper 000's sensor (320 x 240, "
                            "f 247 px, 18 fps; scaled to each camera as the method's V_min is): true image motion "
                            "below this counts as static")
    window_s: Float = Field(_SWITCH.window_s, gt=0, le=600, description="camera_switch: the oracle's averaging "
                            "window (chose_oracle_* look back over it, oracle_regret forward)")
    stride_px: Int = Field(4, ge=1, le=32)
    discount_rotation: Bool = Field(True, description="camera_switch: judge image motion without the part the "
                                    "camera's rotation explains (oracle_localisation.py says why)")
    best_margin: Float = Field(_SWITCH.best_margin, ge=0, lt=1, description="camera_switch: a camera within this relative margin "
                               "of the oracle's best counts as the best (chose_oracle_best)")
    deficit_ratio: Float = Field(_SWITCH.deficit_ratio, gt=0, le=1, description="camera_switch: a view is deficient below this "
                                 "fraction of the best other view's score ...")
    deficit_min: Float = Field(_SWITCH.deficit_min, ge=0, le=1, description="camera_switch: ... and at least this far below it")
    min_occlusion_s: Float = Field(_SWITCH.min_occlusion_s, gt=0, le=600, description="camera_switch: a deficiency this long owes a "
                                   "hand-over; a shorter one is transient")
    false_window_s: Float = Field(_SWITCH.false_window_s, gt=0, le=600, description="camera_switch: a switch away "
                                  "from a view with no occlusion this far back is a false one")
    segment_s: Float = Field(DEFAULT_WINDOW_S, gt=0, le=600, description="camera_select: the oracle's segment")
    min_speed_px: Float = Field(2.0, ge=0, le=1000, description="camera_select: objects faster than this count as moving")
    objects: tuple[str, ...] = ("ball", "green_box")
    template_object: str | None = "target_brick"


# Absent `selection` stays None (validate says what to give); absent `oracle` takes its defaults.
SECTIONS: dict[str, Section] = {"selection": Section(SelectionSpec, required=True), "oracle": Section(OracleSpec)}


def selection_cameras(spec: ScenarioSpec) -> tuple[str, ...]:
    """The cameras the method chooses among, in rig order (ties are broken in this order)."""
    sel = spec.selection
    if sel is not None and sel.cameras is not None:
        resolved = [resolve_camera(spec, c) for c in sel.cameras]
        return tuple(c for c in resolved if c is not None)
    if spec.rig is not None:
        return tuple(f"{u}/left" for u in spec.rig.units)
    return tuple(c.name for c in spec.cameras)


def selection_rate_hz(spec: ScenarioSpec) -> float:
    cameras = selection_cameras(spec)
    rates = camera_rates(spec)
    return min(rates[c] for c in cameras) if cameras else 0.0


def method_params(spec: ScenarioSpec) -> dict[str, Any]:
    """The method's parameters, with a relative template_path resolved against scenes/ (where templates live)."""
    params = dict(spec.selection.params) if spec.selection is not None else {}
    template = params.get("template_path")
    if isinstance(template, str) and not Path(template).is_absolute():
        params["template_path"] = str((scenes_dir() / template).resolve())
    return params


def window_s(spec: ScenarioSpec) -> float:
    """The time window the camera-switch oracle averages over: the scenario's (default 2 s)."""
    return spec.oracle.window_s


def segment_s(spec: ScenarioSpec) -> float:
    """The camera-select oracle's segment: the scenario's (default 2 s)."""
    return spec.oracle.segment_s


def switch_params(spec: ScenarioSpec) -> SwitchParams:
    """The switching metrics' margins and windows, from the scenario's oracle section."""
    o = spec.oracle
    return SwitchParams(window_s=o.window_s, best_margin=o.best_margin, deficit_ratio=o.deficit_ratio,
                        deficit_min=o.deficit_min, min_occlusion_s=o.min_occlusion_s, false_window_s=o.false_window_s)


def validate(spec: ScenarioSpec, file: str, options: LoadOptions = LoadOptions()) -> None:
    """Checks across the selection section, the rig and the method's parameters; errors name file and field.

    A method of this package is built once to check its parameters (their ranges live in its Params). A plugin (an
    import path outside rigbench) is imported, which runs its module's code as `import` would, only when plugins are
    allowed; its class is never called here: its parameters are checked against its signature only.
    """
    from rigbench.algorithms.camera_selection import PolicyLoadError, check_params, is_builtin, load_policy, \
        module_of, resolve_factory

    sel = spec.selection
    if sel is None:
        raise ScenarioError(file, "selection", f"scorer {spec.scorer!r} scores a camera-selection method: give "
                            "selection.method (a registered name or package.module:callable)")
    known = sorted(camera_rates(spec))
    for i, camera in enumerate(sel.cameras or ()):
        if resolve_camera(spec, camera) is None:
            raise ScenarioError(file, f"selection.cameras[{i}]", f"the scenario has no camera {camera!r}; "
                                f"cameras: {known}")
    cameras = selection_cameras(spec)
    main = resolve_camera(spec, sel.main_camera)
    if main is None or main not in cameras:
        raise ScenarioError(file, "selection.main_camera", f"{sel.main_camera!r} is not one of the selection's "
                            f"cameras {list(cameras)} (the rig has units {list(spec.rig.units) if spec.rig else []})")
    builtin = is_builtin(sel.import_path)
    if not builtin and not options.allow_plugins:
        raise ScenarioError(file, "selection.method", f"{sel.method!r} names the plugin module "
                            f"{module_of(sel.import_path)!r}; plugins are off (--no-plugins): a registered method "
                            f"({', '.join(sorted(SELECTION_METHODS))}) or --plugins")
    try:
        resolve_factory(sel.import_path)
    except PolicyLoadError as exc:
        raise ScenarioError(file, "selection.method", f"{exc}; registered methods: {sorted(SELECTION_METHODS)}") \
            from None
    rate_hz = selection_rate_hz(spec)
    frame_s = 1.0 / rate_hz
    params = method_params(spec)
    for key in ("segment_s", "window_s"):
        value = params.get(key)
        if value is not None and (not isinstance(value, (int, float)) or value < frame_s):
            raise ScenarioError(file, f"selection.params.{key}", f"{value!r} is shorter than one frame "
                                f"({frame_s:.4g} s at {rate_hz:g} Hz)")
    for key, value in (("oracle.segment_s", spec.oracle.segment_s), ("oracle.window_s", spec.oracle.window_s)):
        if value is not None and value < frame_s:
            raise ScenarioError(file, key, f"{value!r} is shorter than one frame ({frame_s:.4g} s at {rate_hz:g} Hz)")
    template = params.get("template_path")
    raw_template = sel.params.get("template_path")
    if isinstance(raw_template, str) and not Path(raw_template).is_absolute() \
            and not Path(template).is_relative_to(scenes_dir().resolve()):
        raise ScenarioError(file, "selection.params.template_path", f"{raw_template!r} leads out of scenes/; give "
                            "a path inside scenes/ or an explicit absolute path")
    if template is not None and not Path(str(template)).is_file():
        raise ScenarioError(file, "selection.params.template_path", f"no template image at {template} "
                            "(relative paths are taken from scenes/)")
    try:
        if builtin:  # building one of our methods checks its parameters (names, types, ranges)
            load_policy(sel.import_path, params)
        else:  # a plugin's code is not called while validating: names only
            check_params(sel.import_path, params)
    except (PolicyLoadError, ValueError, TypeError) as exc:
        raise ScenarioError(file, "selection.params", str(exc)) from None
