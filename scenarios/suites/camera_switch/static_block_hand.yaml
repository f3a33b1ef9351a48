# yaml-language-server: $schema=../../schemas/scenario.schema.json
name: camera_switch/static_block_hand
description: |
  Paper 000, section 5.1, the hand variant: the robot stands in the lab with the front camera as its main view; a
  person walks up and covers the front lens with a hand for several seconds. Here the palm is held perfectly still
  (cover_lens tremble_mm 0); the paper's Fig. 4(d) notes that a hand close to the sensor still moves a little, which
  perturbs the optical flow, and static_block_hand_tremble is that case. The method must switch to the oracle's best.
tags: [camera_switch, paper000]
duration_s: 16
seed: 0
world:
  scene: lab
  robot: patrolbot
rig:
  units: [front, back, left, right]
  rate_hz: 18
  # Depth for the localiser the switch serves (visual odometry on the main view, fused with the wheels): the real
  # Guidance streams at most two depth images at once, and a real robot would switch its depth streams with the
  # main camera; the simulation lifts the limit explicitly instead. The selection methods use grey images only.
  depth_model: noisy
  depth_units: [front, back, left, right]
  max_depth_streams: 4
  ultrasonic: false
# Wheels with 1 % opposite scale errors (a heading drift of about 0.05 rad per metre driven): what the visual
# odometry of a good view must correct.
odometry: {scale_error_left: 0.01, scale_error_right: -0.01, slip_sigma: 0.02}
motion: {kind: stand}
people:
  timing_jitter_s: 0.5
  speed_jitter: 0.05
  persons:
    - name: visitor
      start: person_start
      start_yaw_deg: -135
      start_s: 2.5
      actions:
        - {do: walk, to_camera: front, distance_m: 0.45, speed_m_s: 1.0}
        - {do: turn, face_camera: front}
        - {do: cover_lens, camera: front, duration_s: 6.0, distance_m: 0.04}
        - {do: walk, to: person_start, speed_m_s: 1.0}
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
  - {metric: lost_fraction, success: "<= 0.2", acceptable: "<= 0.3"}
  - {metric: frames_ratio_min, success: ">= 1.0"}
