# yaml-language-server: $schema=../../schemas/scenario.schema.json
name: camera_switch/static_block_hand
description: |
  Paper 000, section 5.1, the hand variant: the robot stands in the lab with the front camera as its main view; a
  person walks up and covers the front lens with a hand for several seconds (the paper's Fig. 4(d): a hand close to
  the sensor still moves a little, which perturbs the optical flow). The method must switch to the oracle's best.
tags: [camera_switch, paper000]
duration_s: 16
seed: 0
world:
  scene: lab
  robot: patrolbot
rig:
  units: [front, back, left, right]
  rate_hz: 18
  depth_model: ideal
  depth_units: []
  ultrasonic: false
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
  - {metric: switch_latency_s, success: "<= 3.0", acceptable: "<= 4.0"}
  - {metric: false_switches, success: "<= 0"}
  - {metric: lost_fraction, success: "<= 0.2", acceptable: "<= 0.3"}
  - {metric: frames_ratio_min, success: ">= 1.0"}
