# yaml-language-server: $schema=../../schemas/scenario.schema.json
name: placement/two_paths
description: |
  Paper 002, section 4.3 (Fig. 19) with section 5.4's eye chart (Fig. 29, Table 2): two people pace back and forth
  along two straight paths in the first courtyard, one east-west (4 m) and one north-south (4.5 m), each carrying
  an eye chart of 35 characters at their sides. A rooftop camera (cam_mount_1, 6.5 m up, 640 x 480 at 15 fps) tracks
  them for 30 s; the paths fitted to its tracks place two camera carts (the paper's eROSI robots; a 720 x 480
  camera of 60 deg on a 1 m mast, as the paper's miniDV) by the 2-D form of eq. 5 inside the paved courtyard, less
  the furniture, trees and lamps. The carts start in the north corners looking across the courtyard and are then
  driven to their poses through the same rooftop camera, which finds their orange-front, blue-rear markers. Scored
  on the true paths and on the carts' own frames, before (while observing) and after (once placed).
tags: [placement, surveillance, paper002]
duration_s: 95
seed: 0
world:
  scene: courtyard1
  robot: null
  mounts:
    - {name: cart_a, kind: cart, start: [-8.5, 6.2], start_yaw_deg: -45}
    - {name: cart_b, kind: cart, start: [8.5, 6.2], start_yaw_deg: -135}
rig: null
cameras:
  - {name: overhead, mount: cam_mount_1, width_px: 640, height_px: 480, hfov_deg: 70, rate_hz: 15}
  - {name: view_a, mount: cart_a_mast, width_px: 720, height_px: 480, hfov_deg: 60, rate_hz: 5}
  - {name: view_b, mount: cart_b_mast, width_px: 720, height_px: 480, hfov_deg: 60, rate_hz: 5}
people:
  timing_jitter_s: 0.5
  speed_jitter: 0.05
  persons:
    - name: walker1
      start: [-6.0, 0.0]
      start_yaw_deg: 0
      start_s: 0.5
      eye_chart: true
      clothing: {shirt_rgb: [0.75, 0.15, 0.12], trousers_rgb: [0.15, 0.15, 0.18]}
      actions:
        - {do: walk, to: [-2.0, 0.0], speed_m_s: 1.1}
        - {do: walk, to: [-6.0, 0.0], speed_m_s: 1.1}
        - {do: walk, to: [-2.0, 0.0], speed_m_s: 1.1}
        - {do: walk, to: [-6.0, 0.0], speed_m_s: 1.1}
        - {do: walk, to: [-2.0, 0.0], speed_m_s: 1.1}
        - {do: walk, to: [-6.0, 0.0], speed_m_s: 1.1}
        - {do: walk, to: [-2.0, 0.0], speed_m_s: 1.1}
        - {do: walk, to: [-6.0, 0.0], speed_m_s: 1.1}
        - {do: walk, to: [-2.0, 0.0], speed_m_s: 1.1}
        - {do: walk, to: [-6.0, 0.0], speed_m_s: 1.1}
        - {do: walk, to: [-2.0, 0.0], speed_m_s: 1.1}
        - {do: walk, to: [-6.0, 0.0], speed_m_s: 1.1}
        - {do: walk, to: [-2.0, 0.0], speed_m_s: 1.1}
        - {do: walk, to: [-6.0, 0.0], speed_m_s: 1.1}
        - {do: walk, to: [-2.0, 0.0], speed_m_s: 1.1}
        - {do: walk, to: [-6.0, 0.0], speed_m_s: 1.1}
        - {do: walk, to: [-2.0, 0.0], speed_m_s: 1.1}
        - {do: walk, to: [-6.0, 0.0], speed_m_s: 1.1}
        - {do: walk, to: [-2.0, 0.0], speed_m_s: 1.1}
        - {do: walk, to: [-6.0, 0.0], speed_m_s: 1.1}
        - {do: walk, to: [-2.0, 0.0], speed_m_s: 1.1}
        - {do: walk, to: [-6.0, 0.0], speed_m_s: 1.1}
        - {do: walk, to: [-2.0, 0.0], speed_m_s: 1.1}
        - {do: walk, to: [-6.0, 0.0], speed_m_s: 1.1}
        - {do: walk, to: [-2.0, 0.0], speed_m_s: 1.1}
    - name: walker2
      start: [3.0, 0.5]
      start_yaw_deg: 90
      start_s: 1.0
      height_m: 1.8
      eye_chart: true
      clothing: {pattern: stripes, scale_m: 0.08, shirt_rgb: [0.2, 0.45, 0.25], trousers_rgb: [0.3, 0.3, 0.35]}
      actions:
        - {do: walk, to: [3.0, 5.0], speed_m_s: 1.2}
        - {do: walk, to: [3.0, 0.5], speed_m_s: 1.2}
        - {do: walk, to: [3.0, 5.0], speed_m_s: 1.2}
        - {do: walk, to: [3.0, 0.5], speed_m_s: 1.2}
        - {do: walk, to: [3.0, 5.0], speed_m_s: 1.2}
        - {do: walk, to: [3.0, 0.5], speed_m_s: 1.2}
        - {do: walk, to: [3.0, 5.0], speed_m_s: 1.2}
        - {do: walk, to: [3.0, 0.5], speed_m_s: 1.2}
        - {do: walk, to: [3.0, 5.0], speed_m_s: 1.2}
        - {do: walk, to: [3.0, 0.5], speed_m_s: 1.2}
        - {do: walk, to: [3.0, 5.0], speed_m_s: 1.2}
        - {do: walk, to: [3.0, 0.5], speed_m_s: 1.2}
        - {do: walk, to: [3.0, 5.0], speed_m_s: 1.2}
        - {do: walk, to: [3.0, 0.5], speed_m_s: 1.2}
        - {do: walk, to: [3.0, 5.0], speed_m_s: 1.2}
        - {do: walk, to: [3.0, 0.5], speed_m_s: 1.2}
        - {do: walk, to: [3.0, 5.0], speed_m_s: 1.2}
        - {do: walk, to: [3.0, 0.5], speed_m_s: 1.2}
        - {do: walk, to: [3.0, 5.0], speed_m_s: 1.2}
        - {do: walk, to: [3.0, 0.5], speed_m_s: 1.2}
        - {do: walk, to: [3.0, 5.0], speed_m_s: 1.2}
        - {do: walk, to: [3.0, 0.5], speed_m_s: 1.2}
        - {do: walk, to: [3.0, 5.0], speed_m_s: 1.2}
surveillance:
  cameras: [overhead]
  placement:
    mounts: [cart_a, cart_b]
    cameras: [view_a, view_b]
    form: 2d
    # The paved courtyard 0.8 m from the facades, less the benches, tree trunks and lamp posts with 0.75 m to
    # spare (the cart's half length and half a metre).
    region_xy_m:
      - [[-9.2, -6.7], [9.2, -6.7], [9.2, 6.7], [-9.2, 6.7]]
    exclude_xy_m:
      - [[-6.25, -2.6], [-2.75, -2.6], [-2.75, -0.6], [-6.25, -0.6]]
      - [[2.75, 0.3], [6.25, 0.3], [6.25, 2.3], [2.75, 2.3]]
      - [[-2.6, -6.25], [-0.6, -6.25], [-0.6, -2.75], [-2.6, -2.75]]
      - [[-6.9, 3.3], [-5.1, 3.3], [-5.1, 5.1], [-6.9, 5.1]]
      - [[5.1, -5.1], [6.9, -5.1], [6.9, -3.3], [5.1, -3.3]]
      - [[-9.2, -6.5], [-7.4, -6.5], [-7.4, -4.7], [-9.2, -4.7]]
      - [[-2.1, 0.5], [-0.5, 0.5], [-0.5, 2.1], [-2.1, 2.1]]
      - [[0.5, -2.1], [2.1, -2.1], [2.1, -0.5], [0.5, -0.5]]
      - [[-8.8, -2.1], [-7.2, -2.1], [-7.2, -0.5], [-8.8, -0.5]]
      - [[7.7, 0.5], [9.2, 0.5], [9.2, 2.1], [7.7, 2.1]]
    rounds:
      - {observe_s: [2.0, 32.0], verify_s: [70.0, 95.0]}
scorer: placement
# Written before the first run. Table 2: 5 and 6 of 35 characters recognisable at the initial views, 15 and 17 at the
# optimised ones (+10, +11): success at the paper's, acceptable at half its gain. Both paths recovered from the
# tracks (a spurious path is the paper's own failure, section 4.4); the carts reach poses whose V per line is within
# 0.05 of the plan's (acceptable 0.2); the placed views show each path over at least twice the pixels (acceptable:
# never fewer).
criteria:
  - {metric: rounds_failed, success: "<= 0"}
  - {metric: path_recovery_min, success: ">= 1.0"}
  - {metric: path_angle_error_deg_max, success: "<= 5", acceptable: "<= 10"}
  - {metric: objective_shortfall_max, success: "<= 0.05", acceptable: "<= 0.2"}
  - {metric: pixels_on_target_ratio_min, success: ">= 2.0", acceptable: ">= 1.0"}
  - {metric: chart_readable_final, success: ">= 15", acceptable: ">= 10"}
  - {metric: chart_gain_min, success: ">= 10", acceptable: ">= 5"}
