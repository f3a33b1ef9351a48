# yaml-language-server: $schema=../schemas/suite.schema.json
name: smoke
description: |
  Every scenario family, short and at small resolution: CI runs it (`rigbench batch smoke`); it must stay under
  6 minutes on a 2-core machine with 2 workers. A shortened run cannot meet its full-length criteria (8 s of the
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
  # Paper 000 at 160x120 with the paper's parameters: the methods scale what depends on the image themselves (the
  # ORB cap with the area, 500 -> 125; V_min with the focal length and frame rate); 10-12 s covers the block and
  # the switch. Beside the paper's method, the baselines on the same block, and the limits: a turned robot, a
  # transient crossing, textured clothing, turning in place (with and without ego-motion compensation).
  - scenario: camera_switch/static_block
    set: [rig.width_px=160, rig.height_px=120, rig.focal_px=123.5, duration_s=10]
  - scenario: camera_switch/static_block
    set: [rig.width_px=160, rig.height_px=120, rig.focal_px=123.5, duration_s=10, selection.method=motion_energy]
  - scenario: camera_switch/static_block
    set: [rig.width_px=160, rig.height_px=120, rig.focal_px=123.5, duration_s=10, selection.method=most_features]
  - scenario: camera_switch/static_block_hand
    set: [rig.width_px=160, rig.height_px=120, rig.focal_px=123.5, duration_s=10]
  - scenario: camera_switch/dynamic_forward
    set: [rig.width_px=160, rig.height_px=120, rig.focal_px=123.5, duration_s=12]
  - scenario: camera_switch/static_block_turned
    set: [rig.width_px=160, rig.height_px=120, rig.focal_px=123.5, duration_s=10]
  - scenario: camera_switch/transient_crossing
    set: [rig.width_px=160, rig.height_px=120, rig.focal_px=123.5, duration_s=12]
  - scenario: camera_switch/static_block_textured
    set: [rig.width_px=160, rig.height_px=120, rig.focal_px=123.5, duration_s=10]
  - scenario: camera_switch/turn_in_place
    set: [rig.width_px=160, rig.height_px=120, rig.focal_px=123.5, duration_s=10]
  - scenario: camera_switch/turn_in_place
    set: [rig.width_px=160, rig.height_px=120, rig.focal_px=123.5, duration_s=10, "selection.params={ego_compensation: true}"]
  # Paper 001: five 2 s segments at 160x120 (the full scenario has fifty at 320x240).
  - scenario: camera_select/hrc_testbed
    set:
      - duration_s=10.1
      - "cameras=[{name: cam_1, mount: scene, width_px: 160, height_px: 120, hfov_deg: 45, rate_hz: 30, kind: grey},
                  {name: cam_2, mount: scene, width_px: 160, height_px: 120, hfov_deg: 45, rate_hz: 30, kind: grey},
                  {name: cam_3, mount: scene, width_px: 160, height_px: 120, hfov_deg: 45, rate_hz: 30, kind: grey},
                  {name: cam_4, mount: scene, width_px: 160, height_px: 120, hfov_deg: 45, rate_hz: 30, kind: grey}]"
      - 'criteria=[{metric: segments, success: ">= 5"}, {metric: top1_agreement, success: ">= 0.4"}, {metric: top2_agreement, success: ">= 0.6"}, {metric: frames_ratio_min, success: ">= 1.0"}]'
  # Paper 003: three objects circled (8 to 12 frames a pass) against the full twenty-object database (built once per
  # checkout and cached), and the five-object room; criteria a broken pipeline fails (the full suite has the paper's).
  - scenario: recognition/orbits
    set:
      - "recognition.orbit.kinds=[trash_can, penguin, office_chair]"
      - recognition.orbit.min_observations=8
      - recognition.orbit.max_observations=12
      - recognition.orbit.spacing_m=4.0
      - duration_s=110
      - 'criteria=[{metric: frames_ratio_min, success: ">= 1.0"}, {metric: route_completed, success: ">= 1"}, {metric: collisions, success: "<= 0"}, {metric: objects_never_tracked, success: "<= 0"}, {metric: tracks_scored, success: ">= 3"}]'
  - scenario: recognition/room5
    set:
      - 'criteria=[{metric: frames_ratio_min, success: ">= 1.0"}, {metric: route_completed, success: ">= 1"}, {metric: collisions, success: "<= 0"}, {metric: objects_never_tracked, success: "<= 1"}, {metric: tracks_scored, success: ">= 5"}]'
  # The closed loop: the robot drives two orbits itself on odometry and picks each orbit's direction.
  - scenario: recognition/active
    set:
      - "recognition.orbit.kinds=[penguin, bin_bag]"
      - recognition.orbit.min_observations=8
      - recognition.orbit.max_observations=12
      - recognition.orbit.spacing_m=4.0
      - duration_s=110
      - 'criteria=[{metric: frames_ratio_min, success: ">= 1.0"}, {metric: collisions, success: "<= 0"}, {metric: passes_completed, success: ">= 2"}, {metric: tracks_scored, success: ">= 2"}]'
  # Paper 004: one lap of the office (about 22 m, 150 keyframes) closes the loop where it started; the front + back
  # back end beside the front-only and odometry-only ones. Criteria a broken pipeline fails (the full suite has the
  # paper's): loops closed, not worse than odometry, the checkpoints within Table I's acceptable bound.
  - scenario: slam/manual_loop
    set:
      - duration_s=68
      - 'criteria=[{metric: frames_ratio_min, success: ">= 1.0"}, {metric: collisions, success: "<= 0"}, {metric: loop_closures, success: ">= 1"}, {metric: ate_ratio_to_odometry, success: "<= 1.0"}, {metric: checkpoint_mean_cm, success: "<= 12.8"}, {metric: map_iou_near, success: ">= 0.6"}]'
  # Both floor angles on the first 25 s of the drive: each map against the true grid.
  - scenario: slam/floor_angles
    set:
      - duration_s=25
      - 'criteria=[{metric: frames_ratio_min, success: ">= 1.0"}, {metric: map_iou_near, success: ">= 0.6"}, {metric: map_iou_far, success: ">= 0.4"}, {metric: boundary_error_cm_far, success: "<= 30"}]'
  # The closed loop: to a goal 3 m ahead and back, on the robot's own map; and 90 s of exploration.
  - scenario: nav/goal_pairs
    set:
      - duration_s=45
      - "slam.nav.goals_xy_m=[[3.0, -2.2], [0.0, -2.2]]"
      - 'criteria=[{metric: frames_ratio_min, success: ">= 1.0"}, {metric: collisions, success: "<= 0"}, {metric: goals_reached, success: ">= 1"}, {metric: goal_error_m, success: "<= 0.6"}]'
  - scenario: nav/explore
    set:
      - duration_s=90
      - 'criteria=[{metric: frames_ratio_min, success: ">= 1.0"}, {metric: collisions, success: "<= 0"}, {metric: explored_area_m2_far, success: ">= 10"}]'
  # Paper 002: the first courtyard's two crossings and the fall, 20 s with the sun stepped down at 12 s and back at
  # 16 s; the second courtyard's walker, runner, loiterer and bench sleeper at 320 x 240 for 20 s; the dual camera
  # following a walker for 12 s (wide camera at 320 x 240). Both trackers on every run.
  - scenario: surveillance/courtyard1
    set:
      - duration_s=20
      - "world.lighting=[{light: sun, at_s: 12.0, scale: 0.4}, {light: sun, at_s: 16.0, scale: 1.0}]"
      - 'criteria=[{metric: frames_ratio_min, success: ">= 1.0"}, {metric: ground_error_cm, success: "<= 30", acceptable: "<= 60"}, {metric: mota, success: ">= 0.5", acceptable: ">= 0.2"}]'
  - scenario: surveillance/courtyard2
    set:
      - duration_s=20
      - cameras[0].width_px=320
      - cameras[0].height_px=240
      - 'criteria=[{metric: frames_ratio_min, success: ">= 1.0"}, {metric: ground_error_cm, success: "<= 30", acceptable: "<= 60"}, {metric: mota, success: ">= 0.5", acceptable: ">= 0.2"}]'
  - scenario: ptz/walker
    set:
      - duration_s=12
      - cameras[0].width_px=320
      - cameras[0].height_px=240
      - 'criteria=[{metric: frames_ratio_min, success: ">= 1.0"}, {metric: time_on_target, success: ">= 0.9", acceptable: ">= 0.7"}, {metric: centring_error_y_px_mean, success: "<= 8.77", acceptable: "<= 17.54"}]'
  # Camera placement, the 3-D form: tripods moved by hand after 12 s of tracking, scored for 6 s, the tripods'
  # cameras at half width.
  - scenario: placement/tripods_3d
    set:
      - duration_s=20
      - "surveillance.placement.rounds=[{observe_s: [1.0, 13.0], verify_s: [14.0, 20.0]}]"
      - cameras[1].width_px=360
      - cameras[1].height_px=240
      - cameras[2].width_px=360
      - cameras[2].height_px=240
      - 'criteria=[{metric: frames_ratio_min, success: ">= 1.0"}, {metric: rounds_failed, success: "<= 0"}, {metric: path_recovery_min, success: ">= 1.0"}, {metric: objective_shortfall_max, success: "<= 0.05", acceptable: "<= 0.2"}]'
  # Camera placement, the 2-D form in a closed loop: one round of placement/changing_paths, the cart driven about
  # 6 m through the rooftop camera, its camera at half width.
  - scenario: placement/changing_paths
    set:
      - duration_s=48
      - "surveillance.placement.rounds=[{observe_s: [2.0, 18.0], verify_s: [42.0, 48.0]}]"
      - cameras[1].width_px=360
      - cameras[1].height_px=240
      - 'criteria=[{metric: frames_ratio_min, success: ">= 1.0"}, {metric: rounds_failed, success: "<= 0"}, {metric: path_recovery_min, success: ">= 1.0"}, {metric: arrival_error_m_max, success: "<= 0.1", acceptable: "<= 0.3"}]'
