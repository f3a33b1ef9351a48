# yaml-language-server: $schema=../../schemas/scenario.schema.json
name: camera_switch/dynamic_forward_stop
description: |
  Paper 000, section 5.2 as the paper ran it: the robot drives forward at 0.3 m/s with the front camera as its main
  view, two people step in ahead and block it, and the robot stops for 2 s at the obstruction (36 frames at 18 fps)
  so that the optical flow settles before the camera change. While it stands, every view is static, so the lateral
  views count as good again: the metrics report which camera the method switched to (switched_to_index, rig order
  front, back, left, right) and which the oracle ranks best (oracle_best_index).
tags: [camera_switch, paper000]
duration_s: 16
seed: 0
world:
  scene: corridor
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
motion:
  kind: velocity
  v_m_s: 0.3
  pauses: [[6.5, 2.0]]
people:
  # Two colleagues step out of a doorway 0.45 m ahead of the front camera and walk on abreast at the robot's pace.
  # (One person alone leaves a third of the view open at this distance, and the silhouette of legs that move with
  # the robot counts as static texture: the velocity map then switched in 5 of 10 seeds. Closer than this the
  # swinging legs would reach the lens.) Only the timing varies with the seed, so that the block holds.
  timing_jitter_s: 0.15
  persons:
    - name: walker
      start: [3.0, 0.95]
      start_yaw_deg: -90
      start_s: 5.6
      actions:
        # the camera is at x = 0.96 + 0.3 t m, y = 0.075 m: 0.45 m ahead of it, 0.125 m to its left
        - {do: walk, to: [3.36, 0.2], speed_m_s: 1.0}
        - {do: turn, yaw_deg: 0}
        - {do: wait_until, t_s: 8.6}
        - {do: walk, to: [6.7, 0.2], speed_m_s: 0.3}
    - name: colleague
      start: [3.4, 0.95]
      start_yaw_deg: -90
      start_s: 5.45
      actions:
        - {do: walk, to: [3.36, -0.05], speed_m_s: 1.0}
        - {do: turn, yaw_deg: 0}
        - {do: wait_until, t_s: 8.6}
        - {do: walk, to: [6.7, -0.05], speed_m_s: 0.3}
selection:
  method: velocity_map
  main_camera: front
scorer: camera_switch
criteria:
  - {metric: switched, success: ">= 1"}
  - {metric: switch_latency_s, success: "<= 3.0", acceptable: "<= 4.0"}
  - {metric: false_switches, success: "<= 0", acceptable: "<= 1"}
  - {metric: frames_ratio_min, success: ">= 1.0"}
