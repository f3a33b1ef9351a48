# yaml-language-server: $schema=../../schemas/scenario.schema.json
name: recognition/orbits
description: |
  Paper 003, section III-B and Fig. 5 (odometry contribution). One object of each of the twenty kinds stands on a
  grid in the object room, each turned by a seeded yaw. A Pioneer 3-DX carrying an Asus Xtion (QVGA depth with its
  noise model, processed at 3 frames/s, turned to the robot's left) circles each object once, counter-clockwise,
  from a seeded start bearing, at 0.35 +- 0.1 m/s and a radius of 1.5 +- 0.1 m, for 5 to 30 frames (seeded per
  pass), then drives along the grid's lanes to the next. The view database holds 8 views per object at 1.5 m.
  Scores object and view recognition of mono-view, multi-view (eq. 2 averaged) and multi-view with odometry (the
  HMM), against the number of observations (recognition_curve.csv / .png: the paper's Fig. 5).
tags: [recognition, paper003]
duration_s: 1300
seed: 0
world:
  scene: object_room
  robot: pioneer3dx
rig: null
cameras:
  - {name: rgbd, preset: xtion, width_px: 320, height_px: 240, rate_hz: 3, yaw_deg: 90, pitch_deg: 0}
odometry:
  # As the office loop: per-wheel scale errors of a few tenths of a percent and a little slip.
  scale_error_left: 0.0015
  scale_error_right: -0.001
  slip_sigma: 0.002
recognition:
  camera: rgbd
  layout: orbits
scorer: recognition
criteria:
  - {metric: frames_ratio_min, success: ">= 1.0"}
  - {metric: route_completed, success: ">= 1"}
  - {metric: collisions, success: "<= 0"}
  # Every object circled alone must get a track of its own.
  - {metric: objects_never_tracked, success: "<= 0", acceptable: "<= 1"}
  # Fig. 5: with 25 or more observations multi-view beats mono-view by about 30 % (objects) and 40 % (views), and
  # odometry adds about 7 % over averaging; acceptable: multi-view with odometry helps at all.
  - {metric: gain_object_at_25, success: ">= 0.30", acceptable: ">= 0.10"}
  - {metric: gain_view_at_25, success: ">= 0.40", acceptable: ">= 0.10"}
  - {metric: gain_odom_at_25, success: ">= 0.07", acceptable: ">= 0.0"}
