name: smoke
description: |
  Every scenario family, short and at small resolution: CI runs it (`rigbench batch smoke`); it must stay under
  5 minutes on a 2-core machine with 2 workers. A shortened run cannot meet its full-length criteria (8 s of the
  office loop do not complete it), so an entry that shortens a run also sets criteria that fit its length.
seeds: [0, 1]
runs:
  # 8 s of the office loop (~2.9 m, 2 waypoints) at 160x120, focal scaled with the width, without the 640x480
  # RGB-D sensor (it alone takes 8 s of the 11 s such a run needs on llvmpipe; 2.5 s without it).
  - scenario: drive/office_loop
    set:
      - duration_s=8
      - rig.width_px=160
      - rig.height_px=120
      - rig.focal_px=123.5
      - "cameras=[{name: floor, preset: floor_camera}]"
      - 'criteria=[{metric: frames_ratio_min, success: ">= 1.0"}, {metric: path_length_m, success: ">= 2.5", acceptable: ">= 2.0"}, {metric: odom_ate_m, success: "<= 0.05", acceptable: "<= 0.1"}, {metric: odom_heading_drift_deg, success: "<= 3", acceptable: "<= 5"}]'
  # Camera-switch and camera-select scenarios: enabled when they land.
  # - scenario: camera_switch/static_block
  #   set: []
  # - scenario: camera_switch/dynamic_forward
  #   set: []
  # - scenario: camera_select/hrc_testbed
  #   set: []
