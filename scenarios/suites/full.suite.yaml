# yaml-language-server: $schema=../schemas/suite.schema.json
name: full
description: Every scenario at its own settings (full length and resolution), seeds 0-4.
seeds: [0, 1, 2, 3, 4]
runs:
  - scenario: drive/office_loop
  # Camera switching (paper 000): every scenario with the paper's method and, on the same runs, the three baselines
  # (never switch; most ORB keypoints; least frame-difference energy), so that the table shows what the method adds.
  - scenario: camera_switch/static_block
  - {scenario: camera_switch/static_block, set: [selection.method=keep_main]}
  - {scenario: camera_switch/static_block, set: [selection.method=most_features]}
  - {scenario: camera_switch/static_block, set: [selection.method=motion_energy]}
  - scenario: camera_switch/static_block_hand
  - {scenario: camera_switch/static_block_hand, set: [selection.method=keep_main]}
  - {scenario: camera_switch/static_block_hand, set: [selection.method=most_features]}
  - {scenario: camera_switch/static_block_hand, set: [selection.method=motion_energy]}
  - scenario: camera_switch/static_block_hand_tremble
  - {scenario: camera_switch/static_block_hand_tremble, set: [selection.method=keep_main]}
  - {scenario: camera_switch/static_block_hand_tremble, set: [selection.method=most_features]}
  - {scenario: camera_switch/static_block_hand_tremble, set: [selection.method=motion_energy]}
  - scenario: camera_switch/static_block_textured
  - {scenario: camera_switch/static_block_textured, set: [selection.method=keep_main]}
  - {scenario: camera_switch/static_block_textured, set: [selection.method=most_features]}
  - {scenario: camera_switch/static_block_textured, set: [selection.method=motion_energy]}
  - scenario: camera_switch/static_block_turned
  - {scenario: camera_switch/static_block_turned, set: [selection.method=keep_main]}
  - {scenario: camera_switch/static_block_turned, set: [selection.method=most_features]}
  - {scenario: camera_switch/static_block_turned, set: [selection.method=motion_energy]}
  - scenario: camera_switch/transient_crossing
  - {scenario: camera_switch/transient_crossing, set: [selection.method=keep_main]}
  - {scenario: camera_switch/transient_crossing, set: [selection.method=most_features]}
  - {scenario: camera_switch/transient_crossing, set: [selection.method=motion_energy]}
  - scenario: camera_switch/second_handover
  - {scenario: camera_switch/second_handover, set: [selection.method=keep_main]}
  - {scenario: camera_switch/second_handover, set: [selection.method=most_features]}
  - {scenario: camera_switch/second_handover, set: [selection.method=motion_energy]}
  - scenario: camera_switch/turn_in_place
  - {scenario: camera_switch/turn_in_place, set: [selection.method=keep_main]}
  - {scenario: camera_switch/turn_in_place, set: [selection.method=most_features]}
  - {scenario: camera_switch/turn_in_place, set: [selection.method=motion_energy]}
  - scenario: camera_switch/turn_with_occluder
  - {scenario: camera_switch/turn_with_occluder, set: [selection.method=keep_main]}
  - {scenario: camera_switch/turn_with_occluder, set: [selection.method=most_features]}
  - {scenario: camera_switch/turn_with_occluder, set: [selection.method=motion_energy]}
  - scenario: camera_switch/dynamic_forward
  - {scenario: camera_switch/dynamic_forward, set: [selection.method=keep_main]}
  - {scenario: camera_switch/dynamic_forward, set: [selection.method=most_features]}
  - {scenario: camera_switch/dynamic_forward, set: [selection.method=motion_energy]}
  - scenario: camera_switch/dynamic_forward_stop
  - {scenario: camera_switch/dynamic_forward_stop, set: [selection.method=keep_main]}
  - {scenario: camera_switch/dynamic_forward_stop, set: [selection.method=most_features]}
  - {scenario: camera_switch/dynamic_forward_stop, set: [selection.method=motion_energy]}
  - scenario: camera_switch/dynamic_forward_slow
  - {scenario: camera_switch/dynamic_forward_slow, set: [selection.method=keep_main]}
  - {scenario: camera_switch/dynamic_forward_slow, set: [selection.method=most_features]}
  - {scenario: camera_switch/dynamic_forward_slow, set: [selection.method=motion_energy]}
  - scenario: camera_switch/dynamic_forward_fast
  - {scenario: camera_switch/dynamic_forward_fast, set: [selection.method=keep_main]}
  - {scenario: camera_switch/dynamic_forward_fast, set: [selection.method=most_features]}
  - {scenario: camera_switch/dynamic_forward_fast, set: [selection.method=motion_energy]}
  - scenario: camera_switch/dynamic_forward_textured
  - {scenario: camera_switch/dynamic_forward_textured, set: [selection.method=keep_main]}
  - {scenario: camera_switch/dynamic_forward_textured, set: [selection.method=most_features]}
  - {scenario: camera_switch/dynamic_forward_textured, set: [selection.method=motion_energy]}
  # Beyond the paper: the velocity map with the image motion of the odometry's rotation taken off, where the robot
  # turns (and on a plain block, to show it costs nothing there).
  - {scenario: camera_switch/turn_in_place, set: ["selection.params={ego_compensation: true}"]}
  - {scenario: camera_switch/turn_with_occluder, set: ["selection.params={ego_compensation: true}"]}
  - {scenario: camera_switch/static_block, set: ["selection.params={ego_compensation: true}"]}
  # The paper's parameters on other sensors, not retuned (the method scales what depends on the image itself):
  # 640 x 480 (f doubles with the width) and 30 fps.
  - {scenario: camera_switch/static_block, set: [rig.width_px=640, rig.height_px=480, rig.focal_px=494]}
  - {scenario: camera_switch/static_block, set: [rig.rate_hz=30]}
  - {scenario: camera_switch/dynamic_forward, set: [rig.width_px=640, rig.height_px=480, rig.focal_px=494]}
  - {scenario: camera_switch/dynamic_forward, set: [rig.rate_hz=30]}
  # Paper 001's method on paper 000's tests.
  - {scenario: camera_switch/static_block, set: [selection.method=feature_lifetime]}
  - {scenario: camera_switch/dynamic_forward, set: [selection.method=feature_lifetime]}
  - scenario: camera_select/hrc_testbed
  # Paper 001's FLANN index is the k-means tree; the KD-tree beside it, and the ablation without the lifetime and
  # speed filter (every feature matched to the previous frame counts).
  - {scenario: camera_select/hrc_testbed, set: [selection.params.flann_index=kdtree]}
  - {scenario: camera_select/hrc_testbed, set: [selection.params.lifetime_speed_filter=false]}
  - scenario: recognition/orbits
  # Ablation: eq. 2 normalised by the paper's d_max (the database's largest distance: uniform likelihoods over the K).
  - scenario: recognition/orbits
    set: [recognition.method.normaliser=database]
  - scenario: recognition/room5
  - scenario: recognition/active
  # The same budget and route, always forward: what the active choice of direction is compared with.
  - scenario: recognition/active
    set: [recognition.drive=forward]
  # Paper 004: the back ends (front + back, front only, the four-corner rig) run beside an odometry-only one on the
  # same frames (Fig. 5), both floor angles on the same drive, and the closed loop (goal pairs; 20 min exploring).
  - scenario: slam/manual_loop
  - scenario: slam/camera_configs
  - scenario: slam/floor_angles
  - scenario: nav/goal_pairs
  - scenario: nav/explore
  # Paper 002: the courtyard sequences (section 3.3) and the dual camera (section 6, Table 3).
  - scenario: surveillance/courtyard1
  - scenario: surveillance/courtyard2
  - scenario: ptz/walker
  - scenario: ptz/runner
  - scenario: placement/two_paths
  - scenario: placement/changing_paths
  - scenario: placement/tripods_3d
