# yaml-language-server: $schema=../../schemas/scenario.schema.json
name: ptz/runner
description: |
  Paper 002, section 6 (Fig. 37: "pan/tilt/zoom camera tracking a running person", Table 3): the dual camera of
  ptz/walker, with a walker crossing first and a runner (3.5 m/s, above the paper's 2.25 m/s walking limit) entering
  later. The PTZ camera follows the walker, then hands over to the runner, whose activity ranks higher (Table 1:
  running 2, walking 0), and must keep a fast subject centred at full-height zoom. Scored as ptz/walker, with the
  hand-over's latency.
tags: [ptz, surveillance, paper002]
duration_s: 20
seed: 0
world:
  scene: courtyard2
  robot: null
rig: null
cameras:
  - {name: wide, mount: cam_mount_1, width_px: 720, height_px: 480, hfov_deg: 70, rate_hz: 30}
  - {name: ptz, preset: ptz_vcc50i, mount: cam_mount_ptz, rate_hz: 30}
people:
  timing_jitter_s: 0.5
  speed_jitter: 0.05
  persons:
    - name: walker
      start: [-11.5, -5.0]
      start_yaw_deg: 25
      start_s: 0.5
      clothing: {shirt_rgb: [0.8, 0.7, 0.15], trousers_rgb: [0.2, 0.2, 0.3]}
      actions:
        - {do: walk, to: [10.5, 4.0], speed_m_s: 1.3}
    - name: runner
      start: [11.5, -7.5]
      start_yaw_deg: 150
      start_s: 8.0
      clothing: {pattern: checker, scale_m: 0.1, shirt_rgb: [0.15, 0.3, 0.7], trousers_rgb: [0.1, 0.1, 0.12]}
      actions:
        - {do: walk, to: [-11.0, 3.0], speed_m_s: 3.5}
surveillance:
  cameras: [wide]
  area_of_interest_xy_m: [[-4, 6], [4, 6], [4, 9], [-4, 9]]
  loiter_after_s: 10.0
  alert_from: running
  ptz: {camera: ptz, fill_fraction: 0.8}
scorer: dual_camera
# Written before the first run, from Table 3 (98 frames zoomed to the person's full height: mean error 4.14 px in x
# and 8.77 px in y, std 2.91 and 5.11): success at the paper's means, acceptable at twice them; the person in the
# PTZ view most of the time the head has a target.
criteria:
  - {metric: frames_ratio_min, success: ">= 1.0"}
  - {metric: centring_error_x_px_mean, success: "<= 4.14", acceptable: "<= 8.28"}
  - {metric: centring_error_y_px_mean, success: "<= 8.77", acceptable: "<= 17.54"}
  - {metric: time_on_target, success: ">= 0.9", acceptable: ">= 0.7"}
  # the head slews at 90 deg/s: any hand-over in this courtyard is under a second of travel, plus the tracker's
  # confirmation and the running classification (a speed above 2.25 m/s, filtered)
  - {metric: handover_latency_s, success: "<= 2.0", acceptable: "<= 4.0"}
