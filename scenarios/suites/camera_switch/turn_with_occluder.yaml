# yaml-language-server: $schema=../../schemas/scenario.schema.json
name: camera_switch/turn_with_occluder
description: |
  turn_in_place with a blocked main view: the PatrolBot turns in place at 0.07 rad/s for the whole run (from -32 deg
  to +32 deg), and a person walks up from the front-left and keeps standing 0.25 m in front of the turning front camera
  for about 8 s, stepping after it once a second (the point 0.25 m in front of the lens moves at 2.5 cm/s), then
  walks away. Everything in the image moves now, the background at about 1 px/frame from the turn and the person by
  as much with their shuffling on top, so a test of |v| < V_min no longer tells the occluder from the room. A hand-over
  is owed; the method must make it, to the oracle's best.
tags: [camera_switch, paper000]
duration_s: 16
seed: 0
world:
  scene: lab
  robot: patrolbot
  # 0.07 rad/s x 16 s = 64 deg: from -32 deg to +32 deg, centred on the bench (+x).
  spawn: [0.0, 0.0, -32.0]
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
  v_m_s: 0.0
  omega_rad_s: 0.07
people:
  # The seed moves the person's start by up to 0.5 s and their walking speed by up to 5 %.
  timing_jitter_s: 0.5
  speed_jitter: 0.05
  persons:
    - name: visitor
      start: person_start
      start_yaw_deg: -135
      start_s: 3.0
      actions:
        # 2.3 m at 1 m/s; where the camera points when the walk starts, so the first step after it closes the gap
        # the turn opened meanwhile (2.3 s x 2.5 cm/s = 6 cm).
        - {do: walk, to_camera: front, distance_m: 0.25, speed_m_s: 1.0}
        - {do: turn, face_camera: front}
        - {do: stand, duration_s: 1.0}
        # Seven times: a step after the camera (a few cm at a shuffle), face it, stand a second.
        - {do: walk, to_camera: front, distance_m: 0.25, speed_m_s: 0.3}
        - {do: turn, face_camera: front}
        - {do: stand, duration_s: 1.0}
        - {do: walk, to_camera: front, distance_m: 0.25, speed_m_s: 0.3}
        - {do: turn, face_camera: front}
        - {do: stand, duration_s: 1.0}
        - {do: walk, to_camera: front, distance_m: 0.25, speed_m_s: 0.3}
        - {do: turn, face_camera: front}
        - {do: stand, duration_s: 1.0}
        - {do: walk, to_camera: front, distance_m: 0.25, speed_m_s: 0.3}
        - {do: turn, face_camera: front}
        - {do: stand, duration_s: 1.0}
        - {do: walk, to_camera: front, distance_m: 0.25, speed_m_s: 0.3}
        - {do: turn, face_camera: front}
        - {do: stand, duration_s: 1.0}
        - {do: walk, to_camera: front, distance_m: 0.25, speed_m_s: 0.3}
        - {do: turn, face_camera: front}
        - {do: stand, duration_s: 1.0}
        - {do: walk, to_camera: front, distance_m: 0.25, speed_m_s: 0.3}
        - {do: turn, face_camera: front}
        - {do: stand, duration_s: 1.0}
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
  # The queue must drain into the first bin (NF = 36 frames = 2 s) after the view is blocked, as in static_block.
  - {metric: switch_latency_s, success: "<= 3.0", acceptable: "<= 4.0"}
  - {metric: false_switches, success: "<= 0"}
  - {metric: lost_fraction, success: "<= 0.2", acceptable: "<= 0.3"}
  - {metric: frames_ratio_min, success: ">= 1.0"}
