"""Camera selection for multi-camera rigs: paper 000's velocity map, paper 001's feature lifetime, baselines.

Policies follow `SelectionPolicy` (see `base`); scenarios build them by import path with `load_policy`, e.g.
`rigbench.algorithms.camera_selection:VelocityMapSelector`.
"""

from rigbench.algorithms.camera_selection.base import (
    PolicyLoadError,
    SegmentSelection,
    Selection,
    SelectionPolicy,
    check_params,
    is_builtin,
    load_policy,
    module_of,
    policy_factory,
    resolve_factory,
)
from rigbench.algorithms.camera_selection.baselines import KeepMain, MostFeatures, MostFeaturesParams
from rigbench.algorithms.camera_selection.feature_lifetime import FeatureLifetimeSelector
from rigbench.algorithms.camera_selection.feature_lifetime import Params as FeatureLifetimeParams
from rigbench.algorithms.camera_selection.velocity_map import Params as VelocityMapParams
from rigbench.algorithms.camera_selection.velocity_map import VelocityMapSelector

__all__ = [
    "FeatureLifetimeParams",
    "FeatureLifetimeSelector",
    "KeepMain",
    "MostFeatures",
    "MostFeaturesParams",
    "PolicyLoadError",
    "SegmentSelection",
    "Selection",
    "SelectionPolicy",
    "VelocityMapParams",
    "VelocityMapSelector",
    "check_params",
    "is_builtin",
    "load_policy",
    "module_of",
    "policy_factory",
    "resolve_factory",
]
