# yaml-language-server: $schema=../../schemas/scenario.schema.json
name: camera_switch/static_block_textured
description: |
  static_block with a patterned visitor: the person wears a checked shirt and checked trousers (3 cm checks),
  so the legs that fill the blocked front view are full of ORB corners. A view that loses its features is no longer
  the sign of a block. The person stands still (a kinematic figure does not sway), so the corners on the legs have no
  flow and are static to a |v| < V_min test: by physics, a method that judges a view by its static features cannot
  see this block, and the oracle (which knows the legs are no part of the world) owes a hand-over. Whether a method
  passes is the finding. Otherwise as static_block:
  Paper 000, section 5.1 (static test). The PatrolBot stands in the textured lab with its four-unit Guidance rig at
  18 fps; the front camera is the main (localisation) view. After the queues have filled, a person walks up from the
  front-left, stands 0.25 m in front of the front camera (its legs fill the view) for several seconds, and walks away. The method must notice
  the blocked main view and switch to the camera the oracle ranks best among the others (the lab's back wall is the
  richest remaining view), once, and soon.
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
  # The seed moves the person's start by up to 0.5 s and their walking speed by up to 5 %.
  timing_jitter_s: 0.5
  speed_jitter: 0.05
  persons:
    - name: visitor
      # 3 cm checks: 0.03 m x 247 px / 0.25 m = 30 px cells on the legs that fill the front view (about 10 x 8 cells
      # in view, a corner at every crossing), off-white on the usual blue shirt and dark trousers.
      clothing: {pattern: checker, scale_m: 0.03}
      start: person_start
      start_yaw_deg: -135
      start_s: 3.0
      actions:
        - {do: walk, to_camera: front, distance_m: 0.25, speed_m_s: 1.0}
        - {do: turn, face_camera: front}
        - {do: stand, duration_s: 7.0}
        - {do: walk, to: person_start, speed_m_s: 1.0}
selection:
  method: velocity_map   # paper 000: NF = 36 at 18 fps (window_s 2), 5 bins, V_min 1 px/frame
  main_camera: front
scorer: camera_switch
criteria:
  - {metric: switched, success: ">= 1"}
  - {metric: chose_oracle_best, success: ">= 1"}
  - {metric: chose_oracle_top2, success: ">= 1"}
  # The oracle score lost by the camera switched to, over the 2 s after the switch: within the 5 % margin that
  # counts as the best, at most a quarter lost to pass.
  - {metric: oracle_regret, success: "<= 0.05", acceptable: "<= 0.25"}
  # The queue must drain into the first bin (NF = 36 frames = 2 s) after the view is blocked.
  - {metric: switch_latency_s, success: "<= 3.0", acceptable: "<= 4.0"}
  - {metric: false_switches, success: "<= 0"}
  - {metric: lost_fraction, success: "<= 0.2", acceptable: "<= 0.3"}
  - {metric: frames_ratio_min, success: ">= 1.0"}
