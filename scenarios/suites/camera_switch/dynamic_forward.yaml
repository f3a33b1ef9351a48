name: camera_switch/dynamic_forward
description: |
  Paper 000, section 5.2 (dynamic test, Fig. 6). The PatrolBot drives forward at 0.3 m/s along the textured
  corridor with the front camera as its main view. A person steps out of a doorway just ahead of the robot and walks
  on in front of it at the robot's pace, blocking the front view while the robot keeps driving. The lateral views see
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
  depth_model: ideal
  depth_units: []
  ultrasonic: false
motion:
  kind: velocity
  v_m_s: 0.3
people:
  # Only the timing varies with the seed: the person keeps the robot's pace so that the front view stays blocked.
  timing_jitter_s: 0.25
  persons:
    - name: walker
      start: [3.0, 0.95]
      start_yaw_deg: -90
      start_s: 5.6
      actions:
        # 0.45 m ahead of the front camera when it gets there (the camera is at x = 0.96 + 0.3 t m)
        - {do: walk, to: [3.36, 0.075], speed_m_s: 1.0}
        - {do: walk, to: [6.7, 0.075], speed_m_s: 0.3}
selection:
  method: velocity_map
  main_camera: front
oracle:
  # The person fills most of the front view but not every pixel of it: onset when it covers 40 %.
  onset_dynamic_fraction: 0.4
scorer: camera_switch
criteria:
  - {metric: switched, success: ">= 1"}
  - {metric: chose_oracle_best, success: ">= 1"}
  - {metric: chose_oracle_top2, success: ">= 1"}
  - {metric: switch_latency_s, success: "<= 3.0", acceptable: "<= 4.0"}
  - {metric: false_switches, success: "<= 0"}
  - {metric: lost_fraction, success: "<= 0.25", acceptable: "<= 0.35"}
  - {metric: frames_ratio_min, success: ">= 1.0"}
