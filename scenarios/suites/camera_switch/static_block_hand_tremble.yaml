# yaml-language-server: $schema=../../schemas/scenario.schema.json
name: camera_switch/static_block_hand_tremble
description: |
  Paper 000, section 5.1, the hand variant as the paper's Fig. 4(d) describes it: a hand close to the sensor still
  moves a little, which perturbs the optical flow. The robot stands in the lab with the front camera as its main
  view; a person walks up and covers the front lens with a palm that trembles, 2 mm at 8 Hz (physiological tremor
  is a few millimetres at 8-12 Hz), for several seconds. At 4 to 6 cm from the lens 2 mm is about 247 px x 0.002 m /
  0.05 m = 10 px in the image, so the palm's flow (where it has any texture to track) is far above V_min. The palm
  is plain skin, so the corners it offers are few (its outline and shading): what the tremble moves is mostly the
  edge between palm and room. The method must switch to the oracle's best.
tags: [camera_switch, paper000]
duration_s: 16
seed: 0
world:
  scene: lab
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
        - {do: cover_lens, camera: front, duration_s: 6.0, distance_m: 0.04, tremble_mm: 2.0, tremble_hz: 8.0}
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
