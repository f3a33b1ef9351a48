# yaml-language-server: $schema=../../schemas/scenario.schema.json
name: ptz/walker
description: |
  Paper 002, section 6 (Figs. 30 - 36, Table 3): the dual camera in the second courtyard. A wide fixed camera
  (cam_mount_1, 9.5 m up on the south wing, 720 x 480) tracks a pedestrian walking across the courtyard and steers a
  pan/tilt/zoom camera mounted beside it (cam_mount_ptz, a Canon VC-C50i class head, 320 x 240) through the inverse
  kinematics of eq. 14-16, zoomed from the blob's size to the person's full height; the set-points go out as host
  commands and the head follows them at its servo speed limits. The head is cross-calibrated against the wide
  camera by centring it on the ground markers. Scored on the PTZ images against the person's truth: the centring
  error of Table 3, the time the person is in the PTZ view, the zoom.
tags: [ptz, surveillance, paper002]
duration_s: 25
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
