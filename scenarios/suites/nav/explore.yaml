# yaml-language-server: $schema=../../schemas/scenario.schema.json
name: nav/explore
description: |
  Paper 004, Fig. 6: autonomous exploration. "The robot is dropped into the room with no knowledge ... and is able
  to explore autonomously to build a consistent map of the whole area": 20 minutes of the paper's heuristic (a
  random goal in a 3 x 3 m window around the robot, further away when it lingers, revisits of mapped places to close
  loops), DWA on the free-space map, SLAM with front + back loop closure, two floor cameras (the far one drives, the
  near one maps beside it, as Fig. 6 compares them). Scores collisions, the explored area (and its growth), the
  trajectory and both maps against the simulator's truth.
tags: [nav, slam, paper004]
duration_s: 1200
seed: 0
world:
  scene: office
  robot: pioneer3dx
rig: null
cameras:
  - {name: front, mount: rig_mount, pos_m: [0.2, 0.0, 0.05], yaw_deg: 0, hfov_deg: 80, kind: grey, rate_hz: 10}
  - {name: back, mount: rig_mount, pos_m: [-0.2, 0.0, 0.05], yaw_deg: 180, hfov_deg: 80, kind: grey, rate_hz: 10}
  - {name: floor_far, preset: floor_camera, floor_preset: far, rate_hz: 10}
  - {name: floor_near, preset: floor_camera, floor_preset: near, rate_hz: 10}
odometry:
  scale_error_left: 0.0015
  scale_error_right: -0.001
  slip_sigma: 0.002
slam:
  floor_cameras: [floor_far, floor_near]
  variants:
    front_back: [front, back]
  primary: front_back
  # Ours, not the paper's (the README's findings, 2026-12-25): the floor model a colour histogram trained on the floor
  # the body has since driven over, with the standing runs; closures checked before they enter the graph; a stop
  # while no goal is pursued. On six 300 s explorations (nav_sweep) this collided 8 times (45.9 s in contact, 39
  # stalls) against 11 (176.5 s, 45) for the paper's method, and nav/goal_pairs met its criteria on seeds 0 - 3,
  # which the paper's method failed. The paper's method is this file without these settings.
  method:
    verify_closures: true
    loop_gate_chi2: 16.27
  free_space:
    floor_model: histogram
    train_on: driven
    standing_llr: 6.0
  nav:
    stop_without_goal: true
    mode: explore
scorer: nav
# Written before the first run, from the paper: 20 minutes without a collision; "a consistent map of the whole
# area" (at least 80 % of the room's free floor known; acceptable half); the map's accuracy as in slam/floor_angles.
criteria:
  - {metric: frames_ratio_min, success: ">= 1.0"}
  - {metric: collisions, success: "<= 0"}
  - {metric: explored_fraction, success: ">= 0.8", acceptable: ">= 0.5"}
  - {metric: boundary_error_cm_near, success: "<= 5", acceptable: "<= 10"}
  - {metric: boundary_error_cm_far, success: "<= 15", acceptable: "<= 30"}
  - {metric: ate_ratio_to_odometry, success: "<= 0.5", acceptable: "<= 1.0"}
