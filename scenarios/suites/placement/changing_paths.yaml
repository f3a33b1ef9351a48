# yaml-language-server: $schema=../../schemas/scenario.schema.json
name: placement/changing_paths
description: |
  Paper 002, section 4.3 (Fig. 20): the track / place / move loop run twice, as the paths change. One person paces
  along the north side of the first courtyard (4.5 m, east-west), then goes and paces along a north-south line in
  the north-west (4 m), carrying the eye chart. The rooftop camera (cam_mount_1, 640 x 480 at 15 fps) tracks them;
  after each observation window the paths fitted to its tracks place the one camera cart (a 720 x 480 camera of
  60 deg on a 1 m mast) by the 2-D form of eq. 5, and the cart is driven there through the rooftop camera, which
  finds its marker. The second round starts from where the first left the cart. Scored per round on the true paths
  and on the cart's frames, before and after each move.
tags: [placement, surveillance, paper002]
duration_s: 140
seed: 0
world:
  scene: courtyard1
  robot: null
  mounts:
    - {name: cart, kind: cart, start: [2.0, -3.5], start_yaw_deg: 60}
rig: null
cameras:
  - {name: overhead, mount: cam_mount_1, width_px: 640, height_px: 480, hfov_deg: 70, rate_hz: 15}
  - {name: view, mount: cart_mast, width_px: 720, height_px: 480, hfov_deg: 60, rate_hz: 5}
people:
  timing_jitter_s: 0.5
  speed_jitter: 0.05
  persons:
    - name: walker
      start: [1.0, 5.5]
      start_yaw_deg: 0
      start_s: 1.0
      eye_chart: true
      clothing: {pattern: checker, scale_m: 0.1, shirt_rgb: [0.25, 0.3, 0.7], trousers_rgb: [0.2, 0.2, 0.22]}
      actions:
        - {do: walk, to: [5.5, 5.5], speed_m_s: 1.1}
        - {do: walk, to: [1.0, 5.5], speed_m_s: 1.1}
        - {do: walk, to: [5.5, 5.5], speed_m_s: 1.1}
        - {do: walk, to: [1.0, 5.5], speed_m_s: 1.1}
        - {do: walk, to: [5.5, 5.5], speed_m_s: 1.1}
        - {do: walk, to: [1.0, 5.5], speed_m_s: 1.1}
        - {do: walk, to: [5.5, 5.5], speed_m_s: 1.1}
        - {do: walk, to: [1.0, 5.5], speed_m_s: 1.1}
        - {do: walk, to: [5.5, 5.5], speed_m_s: 1.1}
        - {do: walk, to: [1.0, 5.5], speed_m_s: 1.1}
        - {do: walk, to: [5.5, 5.5], speed_m_s: 1.1}
        - {do: walk, to: [1.0, 5.5], speed_m_s: 1.1}
        - {do: walk, to: [5.5, 5.5], speed_m_s: 1.1}
        - {do: walk, to: [1.0, 5.5], speed_m_s: 1.1}
        - {do: walk, to: [5.5, 5.5], speed_m_s: 1.1}
        - {do: walk, to: [1.0, 5.5], speed_m_s: 1.1}
        - {do: walk, to: [-4.0, 1.0], speed_m_s: 1.3}
        - {do: walk, to: [-4.0, 5.0], speed_m_s: 1.1}
        - {do: walk, to: [-4.0, 1.0], speed_m_s: 1.1}
        - {do: walk, to: [-4.0, 5.0], speed_m_s: 1.1}
        - {do: walk, to: [-4.0, 1.0], speed_m_s: 1.1}
        - {do: walk, to: [-4.0, 5.0], speed_m_s: 1.1}
        - {do: walk, to: [-4.0, 1.0], speed_m_s: 1.1}
        - {do: walk, to: [-4.0, 5.0], speed_m_s: 1.1}
        - {do: walk, to: [-4.0, 1.0], speed_m_s: 1.1}
        - {do: walk, to: [-4.0, 5.0], speed_m_s: 1.1}
        - {do: walk, to: [-4.0, 1.0], speed_m_s: 1.1}
        - {do: walk, to: [-4.0, 5.0], speed_m_s: 1.1}
        - {do: walk, to: [-4.0, 1.0], speed_m_s: 1.1}
        - {do: walk, to: [-4.0, 5.0], speed_m_s: 1.1}
        - {do: walk, to: [-4.0, 1.0], speed_m_s: 1.1}
        - {do: walk, to: [-4.0, 5.0], speed_m_s: 1.1}
        - {do: walk, to: [-4.0, 1.0], speed_m_s: 1.1}
        - {do: walk, to: [-4.0, 5.0], speed_m_s: 1.1}
        - {do: walk, to: [-4.0, 1.0], speed_m_s: 1.1}
        - {do: walk, to: [-4.0, 5.0], speed_m_s: 1.1}
surveillance:
  cameras: [overhead]
  placement:
    mounts: [cart]
    cameras: [view]
    form: 2d
    # The paved courtyard 0.8 m from the facades, less the benches, tree trunks and lamp posts with 0.75 m to
    # spare (the cart's half length and half a metre): the same region as placement/two_paths.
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
      - {observe_s: [2.0, 24.0], verify_s: [50.0, 62.0]}
      - {observe_s: [76.0, 100.0], verify_s: [126.0, 140.0]}
scorer: placement
# Written before the first run, as placement/two_paths's (Table 2 for the eye chart; Fig. 20 gives no numbers):
# every round recovers the person's line and places the cart; the cart's reached pose keeps V per line within 0.05
# of the plan's (acceptable 0.2); each move shows the path over at least twice the pixels (acceptable: never fewer) and
# gains the paper's ten characters (acceptable five).
criteria:
  - {metric: rounds_failed, success: "<= 0"}
  - {metric: path_recovery_min, success: ">= 1.0"}
  - {metric: path_angle_error_deg_max, success: "<= 5", acceptable: "<= 10"}
  - {metric: objective_shortfall_max, success: "<= 0.05", acceptable: "<= 0.2"}
  - {metric: pixels_on_target_ratio_min, success: ">= 2.0", acceptable: ">= 1.0"}
  - {metric: chart_readable_final, success: ">= 15", acceptable: ">= 10"}
  - {metric: chart_gain_min, success: ">= 10", acceptable: ">= 5"}
