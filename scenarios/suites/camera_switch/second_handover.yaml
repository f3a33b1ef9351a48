# yaml-language-server: $schema=../../schemas/scenario.schema.json
name: camera_switch/second_handover
description: |
  Paper 000, section 5.1, twice: the new main view can be blocked too. As in static_block, a person walks up and
  stands 0.25 m in front of the front camera, and stays there; the method must hand over to the back camera (the
  oracle's best of the others: the bookcases). Once it should have (the second person arrives 2.2 s after the latest
  acceptable first switch), a second person walks up behind the robot and stands 0.25 m in front of the back camera
  for 8 s. With front and back both blocked a second hand-over is owed, to a lateral view (the oracle ranks the
  right view, cabinets and a plant, above the plain left wall). Both hand-overs are judged by the same bounds.
tags: [camera_switch, paper000]
duration_s: 22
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
  persons:
    - name: visitor
      # As static_block: 2.3 m at 1 m/s, in front of the front camera from about 5.3 s; the first switch is then due
      # by 8.3 s (acceptable by 9.3 s). The visitor stays until about 21 s.
      start: person_start
      start_yaw_deg: -135
      start_s: 3.0
      actions:
        - {do: walk, to_camera: front, distance_m: 0.25, speed_m_s: 1.0}
        - {do: turn, face_camera: front}
        - {do: stand, duration_s: 15.5}
        - {do: walk, to: person_start, speed_m_s: 1.0}
    - name: colleague
      # From the back-right corner, clear of the rack: 2.3 m to 0.25 m behind the back camera (at x = -0.11 m), in
      # front of it from about 11.5 s; the second switch is due by 14.5 s (acceptable by 15.5 s).
      start: [-1.0, -2.2]
      start_yaw_deg: 65
      start_s: 9.2
      actions:
        - {do: walk, to_camera: back, distance_m: 0.25, speed_m_s: 1.0}
        - {do: turn, face_camera: back}
        - {do: stand, duration_s: 8.0}
        - {do: walk, to: [-1.0, -2.2], speed_m_s: 1.0}
selection:
  method: velocity_map   # paper 000: NF = 36 at 18 fps (window_s 2), 5 bins, V_min 1 px/frame
  main_camera: front
scorer: camera_switch
criteria:
  - {metric: switched, success: ">= 1"}
  # The first switch: to the oracle's best (the back camera), as in static_block.
  - {metric: chose_oracle_best, success: ">= 1"}
  - {metric: oracle_regret, success: "<= 0.05", acceptable: "<= 0.25"}
  # Both owed hand-overs made, each within the time the queue needs to drain (NF = 36 frames = 2 s) plus 1 s.
  - {metric: handovers_made, success: ">= 2"}
  - {metric: switch_latency_s, success: "<= 3.0", acceptable: "<= 4.0"}
  - {metric: second_switch_latency_s, success: "<= 3.0", acceptable: "<= 4.0"}
  - {metric: false_switches, success: "<= 0"}
  - {metric: frames_ratio_min, success: ">= 1.0"}
