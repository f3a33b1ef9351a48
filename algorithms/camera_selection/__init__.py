"""Camera selection for multi-camera rigs: paper 000's velocity map, paper 001's feature lifetime, baselines.

Policies follow `SelectionPolicy` (see `base`, also for its optional `set_calibration` / `observe_odometry`
hooks); scenarios build them by import path with `load_policy`, e.g.
`rigbench.algorithms.camera_selection:VelocityMapSelector`.
"""

from rigbench.algorithms.camera_selection.base import (
    GUIDANCE,
    PolicyLoadError,
    ReferenceSensor,
    SegmentSelection,
    Selection,
    SelectionPolicy,
    UsesCalibration,
    UsesOdometry,
    check_params,
    is_builtin,
    load_policy,
    module_of,
    policy_factory,
    resolve_factory,
)
from rigbench.algorithms.camera_selection.baselines import (
    KeepMain,
    MostFeatures,
    MostFeaturesParams,
    MotionEnergy,
    MotionEnergyParams,
)
from rigbench.algorithms.camera_selection.feature_lifetime import FeatureLifetimeSelector
from rigbench.algorithms.camera_selection.feature_lifetime import Params as FeatureLifetimeParams
from rigbench.algorithms.camera_selection.velocity_map import Params as VelocityMapParams
from rigbench.algorithms.camera_selection.velocity_map import VelocityMapSelector

__all__ = [
    "GUIDANCE",
    "FeatureLifetimeParams",
    "FeatureLifetimeSelector",
    "KeepMain",
    "MostFeatures",
    "MostFeaturesParams",
    "MotionEnergy",
    "MotionEnergyParams",
    "PolicyLoadError",
    "ReferenceSensor",
    "SegmentSelection",
    "Selection",
    "SelectionPolicy",
    "UsesCalibration",
    "UsesOdometry",
    "VelocityMapParams",
    "VelocityMapSelector",
    "check_params",
    "is_builtin",
    "load_policy",
    "module_of",
    "policy_factory",
    "resolve_factory",
]
