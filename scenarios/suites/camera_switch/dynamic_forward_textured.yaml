# yaml-language-server: $schema=../../schemas/scenario.schema.json
name: camera_switch/dynamic_forward_textured
description: |
  dynamic_forward with patterned people: one wears checks, the other a blocky noise pattern (4 cm cells), so the
  view they block is full of ORB corners that move with the robot. Blocking must be detected by motion, not by lost
  texture. Otherwise as dynamic_forward:
  Paper 000, section 5.2 (dynamic test, Fig. 6). The PatrolBot drives forward at 0.3 m/s along the textured
  corridor with the front camera as its main view. Two people step out of a doorway just ahead of the robot and walk
  on abreast in front of it at the robot's pace, blocking the front view while the robot keeps driving. The lateral views see
  the walls stream past (almost no static features), so the method must hand over to the back camera, as the oracle
  does (the back view keeps static texture near its centre of expansion).
tags: [camera_switch, paper000]
duration_s: 16
seed: 0
world:
  scene: corridor
  robot: patrolbot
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
  v_m_s: 0.3
people:
  # Two colleagues step out of a doorway 0.45 m ahead of the front camera and walk on abreast at the robot's pace.
  # (One person alone leaves a third of the view open at this distance, and the silhouette of legs that move with
  # the robot counts as static texture: the velocity map then switched in 5 of 10 seeds. Closer than this the
  # swinging legs would reach the lens.) Only the timing varies with the seed, so that the block holds.
  timing_jitter_s: 0.15
  persons:
    - name: walker
      # 4 cm cells: 0.04 m x 247 px / 0.47 m = 21 px in the front view, about 15 x 11 cells across it.
      clothing: {pattern: checker, scale_m: 0.04}
      start: [3.0, 0.95]
      start_yaw_deg: -90
      start_s: 5.6
      actions:
        # the camera is at x = 0.96 + 0.3 t m, y = 0.075 m: 0.45 m ahead of it, 0.125 m to its left
        - {do: walk, to: [3.36, 0.2], speed_m_s: 1.0}
        - {do: walk, to: [6.7, 0.2], speed_m_s: 0.3}
    - name: colleague
      clothing: {pattern: noise, scale_m: 0.04, shirt_rgb: [0.55, 0.25, 0.20]}
      start: [3.4, 0.95]
      start_yaw_deg: -90
      start_s: 5.45
      actions:
        - {do: walk, to: [3.36, -0.05], speed_m_s: 1.0}
        - {do: walk, to: [6.7, -0.05], speed_m_s: 0.3}
selection:
  method: velocity_map
  main_camera: front
scorer: camera_switch
criteria:
  - {metric: switched, success: ">= 1"}
  - {metric: chose_oracle_best, success: ">= 1"}
  - {metric: chose_oracle_top2, success: ">= 1"}
  # The oracle score lost by the camera switched to, over the 2 s after the switch: within the 5 % margin that
  # counts as the best, at most a quarter lost to pass.
  - {metric: oracle_regret, success: "<= 0.05", acceptable: "<= 0.25"}
  - {metric: switch_latency_s, success: "<= 3.0", acceptable: "<= 4.0"}
  - {metric: false_switches, success: "<= 0"}
  - {metric: lost_fraction, success: "<= 0.25", acceptable: "<= 0.35"}
  - {metric: frames_ratio_min, success: ">= 1.0"}
