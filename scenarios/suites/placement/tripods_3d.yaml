# yaml-language-server: $schema=../../schemas/scenario.schema.json
name: placement/tripods_3d
description: |
  Paper 002, section 5.4 (Figs. 26 - 29, Table 2): placement in three dimensions. Two people pace in the second
  courtyard, one along an east-west line south of the plaza (5 m) and one along a north-south line east of it
  (5 m), each carrying the eye chart. The rooftop camera (cam_mount_1, 9.5 m up on the south wing, 640 x 480 at
  15 fps) tracks them for 28 s; the paths fitted to its tracks (at Z = 1 m, half a person's height) place two
  tripods carrying 720 x 480 cameras of 60 deg (the paper's miniDV cameras) by the 3-D form of eq. 5 with eqs.
  12 - 13 (delta = 0, the side view): position, height between 1.4 and 1.6 m, heading and tilt, the lens's focal
  length fixed. The tripods start in two corners and are moved by hand to their poses at once. Scored on the true
  paths and on the tripods' frames before and after.
tags: [placement, surveillance, paper002]
duration_s: 60
seed: 0
world:
  scene: courtyard2
  robot: null
  mounts:
    - {name: tripod_a, kind: tripod, start: [-9.0, -7.0], start_yaw_deg: 30, height_m: 1.5, start_tilt_deg: -5}
    - {name: tripod_b, kind: tripod, start: [10.0, 7.0], start_yaw_deg: -140, height_m: 1.5, start_tilt_deg: -5}
rig: null
cameras:
  - {name: overhead, mount: cam_mount_1, width_px: 640, height_px: 480, hfov_deg: 70, rate_hz: 15}
  - {name: view_a, mount: tripod_a_head, width_px: 720, height_px: 480, hfov_deg: 60, rate_hz: 5}
  - {name: view_b, mount: tripod_b_head, width_px: 720, height_px: 480, hfov_deg: 60, rate_hz: 5}
people:
  timing_jitter_s: 0.5
  speed_jitter: 0.05
  persons:
    - name: walker_h
      start: [-4.0, -2.5]
      start_yaw_deg: 0
      start_s: 0.5
      eye_chart: true
      clothing: {shirt_rgb: [0.8, 0.7, 0.15], trousers_rgb: [0.2, 0.2, 0.3]}
      actions:
        - {do: walk, to: [1.0, -2.5], speed_m_s: 1.2}
        - {do: walk, to: [-4.0, -2.5], speed_m_s: 1.2}
        - {do: walk, to: [1.0, -2.5], speed_m_s: 1.2}
        - {do: walk, to: [-4.0, -2.5], speed_m_s: 1.2}
        - {do: walk, to: [1.0, -2.5], speed_m_s: 1.2}
        - {do: walk, to: [-4.0, -2.5], speed_m_s: 1.2}
        - {do: walk, to: [1.0, -2.5], speed_m_s: 1.2}
        - {do: walk, to: [-4.0, -2.5], speed_m_s: 1.2}
        - {do: walk, to: [1.0, -2.5], speed_m_s: 1.2}
        - {do: walk, to: [-4.0, -2.5], speed_m_s: 1.2}
        - {do: walk, to: [1.0, -2.5], speed_m_s: 1.2}
        - {do: walk, to: [-4.0, -2.5], speed_m_s: 1.2}
        - {do: walk, to: [1.0, -2.5], speed_m_s: 1.2}
        - {do: walk, to: [-4.0, -2.5], speed_m_s: 1.2}
        - {do: walk, to: [1.0, -2.5], speed_m_s: 1.2}
    - name: walker_v
      start: [6.5, -3.0]
      start_yaw_deg: 90
      start_s: 1.0
      height_m: 1.68
      eye_chart: true
      clothing: {pattern: noise, scale_m: 0.1, shirt_rgb: [0.55, 0.2, 0.45], trousers_rgb: [0.25, 0.25, 0.3]}
      actions:
        - {do: walk, to: [6.5, 2.0], speed_m_s: 1.1}
        - {do: walk, to: [6.5, -3.0], speed_m_s: 1.1}
        - {do: walk, to: [6.5, 2.0], speed_m_s: 1.1}
        - {do: walk, to: [6.5, -3.0], speed_m_s: 1.1}
        - {do: walk, to: [6.5, 2.0], speed_m_s: 1.1}
        - {do: walk, to: [6.5, -3.0], speed_m_s: 1.1}
        - {do: walk, to: [6.5, 2.0], speed_m_s: 1.1}
        - {do: walk, to: [6.5, -3.0], speed_m_s: 1.1}
        - {do: walk, to: [6.5, 2.0], speed_m_s: 1.1}
        - {do: walk, to: [6.5, -3.0], speed_m_s: 1.1}
        - {do: walk, to: [6.5, 2.0], speed_m_s: 1.1}
        - {do: walk, to: [6.5, -3.0], speed_m_s: 1.1}
        - {do: walk, to: [6.5, 2.0], speed_m_s: 1.1}
        - {do: walk, to: [6.5, -3.0], speed_m_s: 1.1}
surveillance:
  cameras: [overhead]
  placement:
    mounts: [tripod_a, tripod_b]
    cameras: [view_a, view_b]
    form: 3d
    heights_m: [1.4, 1.5, 1.6]
    delta_deg: 0.0
    path_height_m: 1.0
    # The courtyard 0.8 m from the facades, less the plaza's lawn and tree, the other trees, the lamp posts and the
    # benches with 0.6 m to spare (a tripod's legs and a person beside it).
    region_xy_m:
      - [[-11.7, -9.2], [11.7, -9.2], [11.7, 9.2], [-11.7, 9.2]]
    exclude_xy_m:
      - [[-2.2, -2.2], [2.2, -2.2], [2.2, 2.2], [-2.2, 2.2]]
      - [[9.0, 1.4], [10.6, 1.4], [10.6, 3.0], [9.0, 3.0]]
      - [[9.5, -8.6], [11.1, -8.6], [11.1, -7.0], [9.5, -7.0]]
      - [[-11.6, 6.8], [-10.0, 6.8], [-10.0, 8.4], [-11.6, 8.4]]
      - [[3.9, -0.7], [5.3, -0.7], [5.3, 0.7], [3.9, 0.7]]
      - [[-0.7, 3.9], [0.7, 3.9], [0.7, 5.3], [-0.7, 5.3]]
      - [[-5.3, -0.7], [-3.9, -0.7], [-3.9, 0.7], [-5.3, 0.7]]
      - [[-9.7, -3.7], [-8.3, -3.7], [-8.3, -2.3], [-9.7, -2.3]]
      - [[4.3, -7.2], [5.7, -7.2], [5.7, -5.8], [4.3, -5.8]]
      - [[-11.7, -1.6], [-10.0, -1.6], [-10.0, 1.6], [-11.7, 1.6]]
      - [[-10.0, -2.55], [-6.8, -2.55], [-6.8, -0.85], [-10.0, -0.85]]
      - [[-10.0, 0.85], [-6.8, 0.85], [-6.8, 2.55], [-10.0, 2.55]]
      - [[-1.6, -5.6], [1.6, -5.6], [1.6, -3.9], [-1.6, -3.9]]
    rounds:
      - {observe_s: [2.0, 30.0], verify_s: [32.0, 60.0]}
scorer: placement
# Written before the first run. Table 2: 5 and 6 of 35 characters at the initial views, 15 and 17 at the optimised
# ones (+10, +11): success at the paper's, acceptable at half its gain; both lines recovered; tripods put by hand
# where planned (V per line as planned, within 0.05); the placed views show each path over at least twice the pixels
# (acceptable: never fewer).
criteria:
  - {metric: rounds_failed, success: "<= 0"}
  - {metric: path_recovery_min, success: ">= 1.0"}
  - {metric: path_angle_error_deg_max, success: "<= 5", acceptable: "<= 10"}
  - {metric: objective_shortfall_max, success: "<= 0.05", acceptable: "<= 0.2"}
  - {metric: pixels_on_target_ratio_min, success: ">= 2.0", acceptable: ">= 1.0"}
  - {metric: chart_readable_final, success: ">= 15", acceptable: ">= 10"}
  - {metric: chart_gain_min, success: ">= 10", acceptable: ">= 5"}
