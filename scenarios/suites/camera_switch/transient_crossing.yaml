# yaml-language-server: $schema=../../schemas/scenario.schema.json
name: camera_switch/transient_crossing
description: |
  Paper 000's velocity map must tell a blocked view from a passing one. The PatrolBot stands in the lab with the front
  camera as its main view; two people cross in front of it at walking pace, one 0.5 m in front of the lens, later one
  1.0 m in front, going the other way. The near crossing covers the view for about 0.8 s, shorter than the oracle's 1 s of
  persistence; the far one is in view for 1.5 s but covers a third of it at most, so the view never loses half its
  score (see the comments); both are shorter than the method's 2 s queue (NF = 36 frames), and the front view is as
  good as before once they have passed. No hand-over is owed: a method that switches is wrong.
tags: [camera_switch, paper000]
duration_s: 14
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
  # The seed moves each start by up to 0.5 s and each walking speed by up to 5 %.
  timing_jitter_s: 0.5
  speed_jitter: 0.05
  # The front camera is at x = 0.11 m, y = 0.075 m, looking along +x with a 66 deg horizontal field of view
  # (320 px, focal 247 px): the view is 0.65 m wide at 0.5 m and 1.3 m wide at 1.0 m. A person is about 0.5 m wide
  # across the arms.
  persons:
    - name: passer
      # 0.5 m in front of the lens at 1.4 m/s: some part of them is in view for (0.65 + 0.5) / 1.4 = 0.8 s.
      start: [0.61, 1.6]
      start_yaw_deg: -90
      start_s: 4.0
      actions:
        - {do: walk, to: [0.61, -1.6], speed_m_s: 1.4}
    - name: other_passer
      # 1.0 m in front at 1.2 m/s, the other way: in view for (1.3 + 0.5) / 1.2 = 1.5 s, covering a third of it at most.
      start: [1.11, -1.6]
      start_yaw_deg: 90
      start_s: 9.0
      actions:
        - {do: walk, to: [1.11, 1.6], speed_m_s: 1.2}
selection:
  method: velocity_map   # paper 000: NF = 36 at 18 fps (window_s 2), 5 bins, V_min 1 px/frame
  main_camera: front
scorer: camera_switch
criteria:
  # The setup: no crossing leaves the main view deficient for the oracle's 1 s, so no hand-over is owed.
  - {metric: handovers_owed, success: "<= 0"}
  - {metric: switches, success: "<= 0"}
  - {metric: false_switches, success: "<= 0"}
  - {metric: frames_ratio_min, success: ">= 1.0"}
