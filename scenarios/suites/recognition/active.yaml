# yaml-language-server: $schema=../../schemas/scenario.schema.json
name: recognition/active
description: |
  Beyond paper 003: active recognition. As recognition/orbits (the object room, a Pioneer 3-DX with an Asus Xtion
  at QVGA and 3 frames/s turned to its left, the twenty-object database of 8 views at 1.5 m, the seeded grid, start
  bearings, radii, speed and per-pass path budgets of 5 to 30 frames), but over the ten hardest kinds only: the
  symmetric boxes and square trash can, and the pairs that share views (box_small / box_medium, chair /
  office_chair, suitcase / printer, bin_bag / penguin). The robot drives itself on odometry (the mission gives the
  object centres and the lanes; the tracker's estimate of each object replaces its centre once seen), and on each
  orbit picks the direction (forward, counter-clockwise, or reversing, clockwise) in which the views of its two
  leading hypotheses differ most (algorithms/recognition/active.py). The baseline is the same file with
  `--set recognition.drive=forward` (always counter-clockwise: the scripted orbit at the same budget).
tags: [recognition, paper003, active]
duration_s: 750
seed: 0
world:
  scene: object_room
  robot: pioneer3dx
rig: null
cameras:
  - {name: rgbd, preset: xtion, width_px: 320, height_px: 240, rate_hz: 3, yaw_deg: 90, pitch_deg: 0}
odometry:
  # As recognition/orbits: per-wheel scale errors of a few tenths of a percent and a little slip. Here the robot
  # drives on this odometry, not on the truth.
  scale_error_left: 0.0015
  scale_error_right: -0.001
  slip_sigma: 0.002
recognition:
  camera: rgbd
  layout: orbits
  drive: active
  orbit:
    kinds: [box_small, box_medium, box_large, trash_can_square, chair, office_chair, suitcase, printer, bin_bag,
            penguin]
scorer: recognition
# Written before the first run. Success is object_accuracy_multi_odom_track at least that of the forward baseline;
# a scenario file cannot compare two runs, so the report sets them side by side and these are absolute.
criteria:
  - {metric: frames_ratio_min, success: ">= 1.0"}
  - {metric: collisions, success: "<= 0"}
  # every one of the ten orbits driven to its budget within the run
  - {metric: passes_completed, success: ">= 10"}
  # Fig. 5: with odometry the HMM reaches about 0.8 of objects on long sequences; half is what it should at least
  # reach on the hardest objects when the robot chooses where to look.
  - {metric: object_accuracy_multi_odom_track, success: ">= 0.8", acceptable: ">= 0.5"}
