# yaml-language-server: $schema=../../schemas/scenario.schema.json
name: drive/office_loop
description: |
  The PatrolBot with the four-unit Guidance rig, the RGB-D sensor and the floor camera drives a closed loop of
  waypoints through the office for about 60 s. Scores raw wheel odometry (integrated from encoder ticks with
  per-wheel scale error and slip) against the true trajectory, and checks every sensor delivered its frames.
tags: [drive, demo]
duration_s: 60
seed: 0
world:
  scene: office
  robot: patrolbot
rig:
  units: [front, back, left, right]
  rate_hz: 20
  depth_model: noisy
  depth_units: [front, back]
cameras:
  - {name: rgbd, preset: xtion}
  - {name: floor, preset: floor_camera}
motion:
  kind: waypoints
  waypoints: loop_
  loop: true
  speed_m_s: 0.4
odometry:
  # Per-wheel scale errors of a few tenths of a percent (0.25 % between the wheels, which sets the heading drift)
  # and a little per-sample slip, drawn from the seed: a well-calibrated robot on a hard floor.
  scale_error_left: 0.0015
  scale_error_right: -0.001
  slip_sigma: 0.002
  rate_hz: 50
scorer: drive
criteria:
  - {metric: frames_ratio_min, success: ">= 1.0"}
  - {metric: route_completed, success: ">= 1"}
  - {metric: path_length_m, success: ">= 20", acceptable: ">= 15"}
  # Bounds for raw odometry with the noise above: a broken encoder, integrator or drive model lands far outside.
  - {metric: odom_ate_m, success: "<= 0.6", acceptable: "<= 1.0"}
  - {metric: odom_endpoint_drift_m, success: "<= 0.8", acceptable: "<= 1.5"}
  - {metric: odom_heading_drift_deg, success: "<= 15", acceptable: "<= 25"}
