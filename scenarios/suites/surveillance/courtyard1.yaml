# yaml-language-server: $schema=../../schemas/scenario.schema.json
name: surveillance/courtyard1
description: |
  Paper 002, section 3.3.1.1, first courtyard, sequence 1 (Figs. 6 and 7): two pedestrians cross the courtyard in
  different directions; pedestrian 2 trips and falls, lies fallen for 9.4 s, gets up and later walks through the
  area of interest for about 4.6 s. Mid-run the sun goes behind a cloud and comes back: "a very sudden change in the
  outdoor lighting conditions causing a problem for the background segmentation method". One rooftop camera on the
  south wing (cam_mount_1, 6.5 m up) at the paper's first resolution, 320 x 240 at 30 fps. The tracker sees the
  frames and the calibration (the homography from the ground markers) only; the baseline tracker runs beside it.
tags: [surveillance, paper002]
duration_s: 40
seed: 0
world:
  scene: courtyard1
  robot: null
  # The sun dimmed to 40 % at 16 s and back at 24 s, while pedestrian 2 lies on the ground.
  lighting:
    - {light: sun, at_s: 16.0, scale: 0.4}
    - {light: sun, at_s: 24.0, scale: 1.0}
rig: null
cameras:
  - {name: wide, mount: cam_mount_1, width_px: 320, height_px: 240, hfov_deg: 60, rate_hz: 30}
people:
  # The seed moves each start by up to 0.5 s and each speed by up to 5 %.
  timing_jitter_s: 0.5
  speed_jitter: 0.05
  loiter_s: 20.0
  persons:
    - name: ped1
      # along the east-west path, west to east
      start: [-9.0, 0.3]
      start_yaw_deg: 0
      start_s: 0.5
      clothing: {shirt_rgb: [0.75, 0.15, 0.12], trousers_rgb: [0.15, 0.15, 0.18]}
      actions:
        - {do: walk, to: [9.0, 0.6], speed_m_s: 1.3}
    - name: ped2
      # from the south-east door towards the centre, falls; fallen 9.4 s in all (the fall's 1 s, 6.4 s on the
      # ground, and getting up until upright); then north-east through the area of interest (x 3 - 8, y 2 - 6)
      start: [5.0, -6.3]
      start_yaw_deg: 150
      start_s: 1.0
      height_m: 1.8
      clothing: {pattern: stripes, scale_m: 0.08, shirt_rgb: [0.2, 0.45, 0.25], trousers_rgb: [0.3, 0.3, 0.35]}
      actions:
        - {do: walk, to: [-1.5, -2.5], speed_m_s: 1.4}
        - {do: fall, duration_s: 1.0}
        - {do: stand, duration_s: 6.4}
        - {do: get_up, duration_s: 2.0}
        - {do: walk, to: [2.2, 2.6], speed_m_s: 1.2}
        - {do: walk, to: [8.6, 4.6], speed_m_s: 1.4}
        - {do: walk, to: [9.2, 6.5], speed_m_s: 1.4}
surveillance:
  cameras: [wide]
  area_of_interest_xy_m: [[3, 2], [8, 2], [8, 6], [3, 6]]
  loiter_after_s: 20.0
  alert_from: running
scorer: track
# Written before the first run. Section 3.3's claims: both pedestrians tracked across the courtyard, the fall and the
# area of interest detected and signalled; the lighting step is the paper's own failure (a diverging path), so the
# success level asks the method to survive it and the acceptable level allows the paper's divergence.
criteria:
  - {metric: frames_ratio_min, success: ">= 1.0"}
  # a blob's foot point at 320 x 240 from 6.5 m: a pixel spans 4 - 8 cm of ground at 5 - 12 m; a few pixels of
  # blur and shadow at the feet
  - {metric: ground_error_cm, success: "<= 30", acceptable: "<= 60"}
  - {metric: mota, success: ">= 0.8", acceptable: ">= 0.5"}
  - {metric: idf1, success: ">= 0.8", acceptable: ">= 0.5"}
  - {metric: id_switches, success: "<= 0", acceptable: "<= 2"}
  # fallen 9.4 s: detected within the classifier's second and kept
  - {metric: activity_recall_fallen, success: ">= 0.8", acceptable: ">= 0.5"}
  - {metric: alert_latency_s_fallen, success: "<= 2.0", acceptable: "<= 4.0"}
  - {metric: activity_recall_in_area_of_interest, success: ">= 0.8", acceptable: ">= 0.5"}
  - {metric: alerts_missed, success: "<= 0", acceptable: "<= 1"}
