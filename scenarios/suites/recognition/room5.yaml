# yaml-language-server: $schema=../../schemas/scenario.schema.json
name: recognition/room5
description: |
  Paper 003, section III-C and Fig. 7 (multi-object recognition). Five objects stand in the middle of the object
  room, a person 0.55 m from a fan among them (the paper's merged track), each moved by up to 0.15 m and turned by up
  to 20 deg from the seed. The Pioneer 3-DX with the left-looking Xtion (QVGA, 3 frames/s) drives once around them
  at 0.35 m/s, 2.3 m from their middle, so that they are seen from every side, at 1.3 to 3.3 m, occluding each
  other. Scores per-track object and view recognition and the tracking failures (never tracked, split, merged).
tags: [recognition, paper003]
duration_s: 60
seed: 0
world:
  scene: object_room
  robot: pioneer3dx
  spawn: [2.3, 0.0, 90.0]
rig: null
cameras:
  - {name: rgbd, preset: xtion, width_px: 320, height_px: 240, rate_hz: 3, yaw_deg: 90, pitch_deg: 0}
odometry:
  scale_error_left: 0.0015
  scale_error_right: -0.001
  slip_sigma: 0.002
objects:
  - {name: person, kind: person, xy: [0.45, 0.55], yaw_deg: 200}
  - {name: fan, kind: fan, xy: [0.55, 0.0], yaw_deg: 160}
  - {name: office_chair, kind: office_chair, xy: [-0.6, 0.6], yaw_deg: 30}
  - {name: box_medium, kind: box_medium, xy: [-0.5, -0.7], yaw_deg: 75}
  - {name: penguin, kind: penguin, xy: [0.35, -0.8], yaw_deg: -40}
motion:
  kind: waypoints
  # One lap, counter-clockwise, every 15 deg on a circle of 2.3 m around the group, back to the start.
  waypoints: [[2.222, 0.595], [1.992, 1.15], [1.626, 1.626], [1.15, 1.992], [0.595, 2.222], [0.0, 2.3],
              [-0.595, 2.222], [-1.15, 1.992], [-1.626, 1.626], [-1.992, 1.15], [-2.222, 0.595], [-2.3, 0.0],
              [-2.222, -0.595], [-1.992, -1.15], [-1.626, -1.626], [-1.15, -1.992], [-0.595, -2.222], [0.0, -2.3],
              [0.595, -2.222], [1.15, -1.992], [1.626, -1.626], [1.992, -1.15], [2.222, -0.595], [2.3, 0.0]]
  speed_m_s: 0.35
recognition:
  camera: rgbd
  layout: given
  jitter: {xy_m: 0.15, yaw_deg: 20}
scorer: recognition
criteria:
  - {metric: frames_ratio_min, success: ">= 1.0"}
  - {metric: route_completed, success: ">= 1"}
  - {metric: collisions, success: "<= 0"}
  # Fig. 7: with odometry 80 % of the objects and 42 % of the views right (mono-view: 34 %); acceptable: 60 % and
  # 30 %.
  - {metric: object_accuracy_multi_odom_track, success: ">= 0.8", acceptable: ">= 0.6"}
  - {metric: view_accuracy_multi_odom_track, success: ">= 0.42", acceptable: ">= 0.3"}
