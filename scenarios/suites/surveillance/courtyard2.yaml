# yaml-language-server: $schema=../../schemas/scenario.schema.json
name: surveillance/courtyard2
description: |
  Paper 002, section 3.3.1.2, second courtyard (Figs. 10 - 15), its sequences at once: a pedestrian walks across, one
  walks and then runs through the area of interest at the top of the image (sequence 4), one loiters for an
  extended period (sequence 5), one walks up to a bench and lies down on it (sequence 6: "the system classified the
  pedestrian as loitering once he or she had remained on the bench for an extended period"). One rooftop camera on
  the south wing (cam_mount_1, 9.5 m up) at the paper's later resolution, 720 x 480 at 30 fps. The tracker sees the
  frames and the calibration (the homography from the ground markers) only; the baseline tracker runs beside it.
tags: [surveillance, paper002]
duration_s: 45
seed: 0
world:
  scene: courtyard2
  robot: null
rig: null
cameras:
  - {name: wide, mount: cam_mount_1, width_px: 720, height_px: 480, hfov_deg: 70, rate_hz: 30}
people:
  timing_jitter_s: 0.5
  speed_jitter: 0.05
  loiter_s: 10.0
  persons:
    - name: walker
      start: [-11.5, -6.0]
      start_yaw_deg: 25
      start_s: 0.5
      clothing: {shirt_rgb: [0.8, 0.7, 0.15], trousers_rgb: [0.2, 0.2, 0.3]}
      actions:
        - {do: walk, to: [11.0, 4.0], speed_m_s: 1.3}
    - name: runner
      # walks in from the east, then runs (3.5 m/s, above the paper's 2.25 m/s) along the area of interest
      start: [10.5, -8.0]
      start_yaw_deg: 120
      start_s: 2.0
      clothing: {pattern: checker, scale_m: 0.1, shirt_rgb: [0.15, 0.3, 0.7], trousers_rgb: [0.1, 0.1, 0.12]}
      actions:
        - {do: walk, to: [5.5, 4.5], speed_m_s: 1.4}
        - {do: walk, to: [-5.5, 7.5], speed_m_s: 3.5}
        - {do: walk, to: [-11.0, 8.5], speed_m_s: 1.4}
    - name: loiterer
      start: [5.0, -3.0]
      start_yaw_deg: 180
      start_s: 1.0
      height_m: 1.65
      clothing: {shirt_rgb: [0.7, 0.2, 0.5], trousers_rgb: [0.35, 0.3, 0.25]}
      actions:
        - {do: loiter, duration_s: 35.0, radius_m: 1.0, speed_m_s: 0.5}
    - name: sleeper
      # to the bench south of the plaza, lies on it for 25 s
      start: [-4.5, -8.5]
      start_yaw_deg: 45
      start_s: 1.5
      clothing: {pattern: stripes, scale_m: 0.08, shirt_rgb: [0.25, 0.5, 0.3], trousers_rgb: [0.3, 0.3, 0.35]}
      actions:
        - {do: lie_down, bench: bench_4, duration_s: 25.0}
surveillance:
  cameras: [wide]
  area_of_interest_xy_m: [[-4, 6], [4, 6], [4, 9], [-4, 9]]
  loiter_after_s: 10.0
  alert_from: running
scorer: track
# Written before the first run. Section 3.3's claims: every pedestrian tracked, the runner told from the walkers by
# speed alone, the loiterer and the bench sleeper signalled as loitering, the area of interest detected.
criteria:
  - {metric: frames_ratio_min, success: ">= 1.0"}
  # 720 x 480 from 9.5 m: a pixel spans 2 - 5 cm of ground at 10 - 20 m
  - {metric: ground_error_cm, success: "<= 30", acceptable: "<= 60"}
  - {metric: mota, success: ">= 0.8", acceptable: ">= 0.5"}
  - {metric: idf1, success: ">= 0.8", acceptable: ">= 0.5"}
  - {metric: id_switches, success: "<= 0", acceptable: "<= 2"}
  - {metric: activity_recall_running, success: ">= 0.8", acceptable: ">= 0.5"}
  - {metric: activity_recall_loitering, success: ">= 0.8", acceptable: ">= 0.5"}
  - {metric: activity_recall_in_area_of_interest, success: ">= 0.8", acceptable: ">= 0.5"}
  - {metric: alert_latency_s_loitering, success: "<= 2.0", acceptable: "<= 5.0"}
  - {metric: alerts_missed, success: "<= 0", acceptable: "<= 1"}
