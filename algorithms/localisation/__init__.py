"""Localisation on the camera the switch chose (paper 000's purpose: stay localised).

`visual_odometry`: frame-to-frame VO on one grey camera with its depth (OpenCV corners, LK, PnP RANSAC), as planar
base motion with a covariance. `fusion`: that VO fused with wheel odometry by inverse-covariance weighting behind a
chi-square gate, re-initialised at each camera switch. numpy, scipy and OpenCV only: no simulator, no ground truth.
"""

from rigbench.algorithms.localisation.fusion import FusedLocaliser, LocaliserEstimate
from rigbench.algorithms.localisation.visual_odometry import FrameToFrameVo, VoIncrement, VoParams, VoWorkShare

__all__ = ["FrameToFrameVo", "FusedLocaliser", "LocaliserEstimate", "VoIncrement", "VoParams", "VoWorkShare"]
