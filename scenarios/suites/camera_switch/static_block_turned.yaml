# yaml-language-server: $schema=../../schemas/scenario.schema.json
name: camera_switch/static_block_turned
description: |
  Paper 000, section 5.1 (static test) with the robot turned: static_block rotated by -90 deg about the lab's centre,
  so the front camera faces the right (-y) wall and the back camera the plain left (+y) wall. A person walks up from
  the robot's front-left, stands 0.25 m in front of the front camera for several seconds and walks away. The best
  remaining view is now NOT the back one: the oracle ranks the lateral views (the bench, +x, and the bookcases, -x)
  far above the back (a run of the oracle gave left 0.242, right 0.234, back 0.089), and the two lateral views are
  within the 5 % margin that counts as the best. A method must not hand over to the back camera by habit.
tags: [camera_switch, paper000]
duration_s: 16
seed: 0
world:
  scene: lab
  robot: patrolbot
  spawn: [0.0, 0.0, -90.0]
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
  # The seed moves the person's start by up to 0.5 s and their walking speed by up to 5 %.
  timing_jitter_s: 0.5
  speed_jitter: 0.05
  persons:
    - name: visitor
      # static_block's person_start (1.77, 1.77) rotated by -90 deg with the robot, facing the robot.
      start: [1.77, -1.77]
      start_yaw_deg: 135
      start_s: 3.0
      actions:
        - {do: walk, to_camera: front, distance_m: 0.25, speed_m_s: 1.0}
        - {do: turn, face_camera: front}
        - {do: stand, duration_s: 7.0}
        - {do: walk, to: [1.77, -1.77], speed_m_s: 1.0}
selection:
  method: velocity_map   # paper 000: NF = 36 at 18 fps (window_s 2), 5 bins, V_min 1 px/frame
  main_camera: front
scorer: camera_switch
criteria:
  - {metric: switched, success: ">= 1"}
  - {metric: chose_oracle_best, success: ">= 1"}
  - {metric: chose_oracle_top2, success: ">= 1"}
  # The oracle score lost by the camera switched to, over the 2 s after the switch: within the 5 % margin that
  # counts as the best, at most a quarter lost to pass (the back view would lose about 60 %).
  - {metric: oracle_regret, success: "<= 0.05", acceptable: "<= 0.25"}
  # The queue must drain into the first bin (NF = 36 frames = 2 s) after the view is blocked.
  - {metric: switch_latency_s, success: "<= 3.0", acceptable: "<= 4.0"}
  - {metric: false_switches, success: "<= 0"}
  - {metric: lost_fraction, success: "<= 0.2", acceptable: "<= 0.3"}
  - {metric: frames_ratio_min, success: ">= 1.0"}
