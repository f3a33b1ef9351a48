"""Paper 002's low-resolution pedestrian tracking and activity recognition (../shared/papers/002_*.txt, section 3).

One stage a module: `ground` (the image <-> ground homography, eq. 1), `background` (MOG2, morphology, blobs),
`kalman` (a constant-velocity filter per pedestrian on the ground), `assign` (gating, assignment, life cycle),
`activity` (Table 1's classes and the operator's alerts) and `pipeline` (the stages in order); `bench` times the
pipeline against a naive background model. numpy, scipy and OpenCV only: no simulator, no ground truth.
"""

from rigbench.algorithms.tracking.activity import (ActivityClassifier, ActivityError, ActivityParams, Alert,
                                                   AreaOfInterest, TrackKinematics)
from rigbench.algorithms.tracking.assign import AssociationError, AssociationParams
from rigbench.algorithms.tracking.background import Blob, SegmentationError, SegmentationParams
from rigbench.algorithms.tracking.ground import (GroundCalibrationParams, GroundHomography, HomographyError,
                                                 calibrate_ground_homography, foot_points_px)
from rigbench.algorithms.tracking.kalman import KalmanError, KalmanParams
from rigbench.algorithms.tracking.pipeline import (PedestrianTracker, TrackerError, TrackerOutput, TrackerParams,
                                                   TrackReport)

__all__ = [
    "ActivityClassifier", "ActivityError", "ActivityParams", "Alert", "AreaOfInterest", "AssociationError",
    "AssociationParams", "Blob", "GroundCalibrationParams", "GroundHomography", "HomographyError", "KalmanError",
    "KalmanParams", "PedestrianTracker", "SegmentationError", "SegmentationParams", "TrackKinematics",
    "TrackReport", "TrackerError", "TrackerOutput", "TrackerParams", "calibrate_ground_homography",
    "foot_points_px",
]
