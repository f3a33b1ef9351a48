# yaml-language-server: $schema=../../schemas/scenario.schema.json
name: camera_switch/turn_in_place
description: |
  Paper 000's velocity map assumes a camera whose static features stand still in the image; a turning robot moves
  them all. The PatrolBot turns in place in the empty lab at 0.07 rad/s for the whole run (about 1 px/frame at the
  image centre: 0.07 rad/s x 247 px / 18 fps = 0.96 px/frame, at the paper's V_min of 1 px/frame), sweeping the
  front view from 32 deg right of the bench to 32 deg left of it, so that the front view stays on the richest side of
  the room throughout. No one is in view and no view is blocked: no hand-over is owed and a switch is a false one.
tags: [camera_switch, paper000]
duration_s: 16
seed: 0
world:
  scene: lab
  robot: patrolbot
  # 0.07 rad/s x 16 s = 64 deg: from -32 deg to +32 deg, centred on the bench (+x).
  spawn: [0.0, 0.0, -32.0]
rig:
  units: [front, back, left, right]
  rate_hz: 18
  # Depth on every unit for the localiser that the switch serves. The real Guidance streams at most two depth images
  # at once, so a real robot would switch its depth streams with the main camera; the simulation lifts that limit
  # explicitly (max_depth_streams 4).
  depth_model: noisy
  depth_units: [front, back, left, right]
  max_depth_streams: 4
  ultrasonic: false
# A little wheel-odometry error (1 % per wheel, opposite signs: a slow drift in heading) for the localiser.
odometry: {scale_error_left: 0.01, scale_error_right: -0.01, slip_sigma: 0.02}
motion:
  kind: velocity
  v_m_s: 0.0
  omega_rad_s: 0.07
selection:
  method: velocity_map   # paper 000: NF = 36 at 18 fps (window_s 2), 5 bins, V_min 1 px/frame
  main_camera: front
scorer: camera_switch
criteria:
  # The setup: the front view never becomes deficient, so no hand-over is owed.
  - {metric: handovers_owed, success: "<= 0"}
  - {metric: switches, success: "<= 0"}
  - {metric: false_switches, success: "<= 0"}
  - {metric: frames_ratio_min, success: ">= 1.0"}
