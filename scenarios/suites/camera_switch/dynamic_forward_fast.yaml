# yaml-language-server: $schema=../../schemas/scenario.schema.json
name: camera_switch/dynamic_forward_fast
description: |
  Paper 000, section 5.2 (dynamic test) at 0.45 m/s instead of 0.3 m/s: one and a half times dynamic_forward's
  image motion (the side walls stream past the lateral cameras at 247 px x 0.45 m/s / 1.1 m / 18 fps = 5.6
  px/frame), and the block begins at 4.3 s, 2.3 s after the method's 2 s queue (NF = 36 frames) has filled.
  As in dynamic_forward, the PatrolBot drives forward along the textured corridor with the front camera as its main
  view; two people step out of a doorway just ahead of the robot and walk on abreast in front of it at the robot's
  pace, blocking the front view while the robot keeps driving. The method must hand over to the back camera, as the
  oracle does. Everything but the speed, and the people's times that follow from it, is dynamic_forward's.
tags: [camera_switch, paper000]
duration_s: 14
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
  v_m_s: 0.45
people:
  # dynamic_forward's two colleagues, timed for 0.45 m/s. The camera is at x = 0.96 + 0.45 t m, y = 0.075 m. In
  # dynamic_forward (0.3 m/s) the walker reaches (3.36, 0.2), 0.832 m from the doorway at 1 m/s, at 6.43 s, when
  # the camera is at x = 2.89 (0.47 m behind them); the colleague walks 1.0 m and starts 0.15 s earlier. Here the
  # camera is at x = 2.89 at t = 1.93 / 0.45 = 4.29 s, so the walker starts at 4.29 - 0.83 = 3.46 s and the
  # colleague at 3.31 s; then both walk on at 0.45 m/s. The run ends 14 - 4.29 s after the block
  # begins, as dynamic_forward's 16 s do 9.6 s after it; they walk on to x = 8.1, which they
  # do not reach before the end.
  # Only the timing varies with the seed, so that the block holds.
  timing_jitter_s: 0.15
  persons:
    - name: walker
      start: [3.0, 0.95]
      start_yaw_deg: -90
      start_s: 3.46
      actions:
        - {do: walk, to: [3.36, 0.2], speed_m_s: 1.0}
        - {do: walk, to: [8.1, 0.2], speed_m_s: 0.45}
    - name: colleague
      start: [3.4, 0.95]
      start_yaw_deg: -90
      start_s: 3.31
      actions:
        - {do: walk, to: [3.36, -0.05], speed_m_s: 1.0}
        - {do: walk, to: [8.1, -0.05], speed_m_s: 0.45}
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
