# yaml-language-server: $schema=../../schemas/scenario.schema.json
name: nav/goal_pairs
description: |
  Paper 004, section III-E and IV: goal-directed navigation, "the robot is able to move repeatably between any pair
  of points indicated in the map". The Pioneer 3-DX with the front / back / far floor rig starts at the office's
  spawn and drives itself, on its SLAM pose and its free-space map only, between two points on opposite sides of
  the central desk block, twice there and back: a global path on the map (A*, unknown space allowed at a cost, as
  the map is built on the way) and the Dynamic Window Approach on the obstacle boundaries of the recent keyframes'
  fused local maps. Scores the true error at each goal the navigator says it reached, collisions, and the map.
tags: [nav, slam, paper004]
duration_s: 240
seed: 0
world:
  scene: office
  robot: pioneer3dx
rig: null
cameras:
  - {name: front, mount: rig_mount, pos_m: [0.2, 0.0, 0.05], yaw_deg: 0, hfov_deg: 80, kind: grey, rate_hz: 10}
  - {name: back, mount: rig_mount, pos_m: [-0.2, 0.0, 0.05], yaw_deg: 180, hfov_deg: 80, kind: grey, rate_hz: 10}
  - {name: floor, preset: floor_camera, floor_preset: far, rate_hz: 10}
odometry:
  scale_error_left: 0.0015
  scale_error_right: -0.001
  slip_sigma: 0.002
slam:
  floor_cameras: [floor]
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
    mode: goals
    goals_xy_m: [[3.0, -2.2], [-3.0, 2.2], [3.0, -2.2], [-3.0, 2.2]]
scorer: nav
# Written before the first run: every goal reached and none given up; the true error at a goal at most the
# navigator's tolerance (0.3 m) plus Table I's largest localisation error (10.77 cm); never a collision.
criteria:
  - {metric: frames_ratio_min, success: ">= 1.0"}
  - {metric: collisions, success: "<= 0"}
  - {metric: goals_reached, success: ">= 4", acceptable: ">= 2"}
  - {metric: goals_given_up, success: "<= 0", acceptable: "<= 1"}
  - {metric: goal_error_m, success: "<= 0.41", acceptable: "<= 0.6"}
