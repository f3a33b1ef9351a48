# yaml-language-server: $schema=../../schemas/scenario.schema.json
name: camera_select/hrc_testbed
description: |
  Paper 001's test bed in simulation: a fenced manufacturing cell with two static robot arms, coloured bricks with
  high-contrast fiducial marks, a foam ball, a green box and the identification target (a crate in the bricks'
  livery), watched by four fixed cameras at 30 fps. An operator walks round the table and carries the ball, the box
  and the crate from place to place for 100 s, cut into 50 segments of 2 s. Paper 001's feature-lifetime method ranks
  the cameras per segment for tracking (stable moving SIFT features) and for identification (matches to the
  template image of the crate); the rankings are compared with the oracle's (the operator and the objects visible
  and moving; the crate visible). The paper's method agreed with a human on 18 of 50 segments as first best and 14
  of 50 as second best.
tags: [camera_select, paper001]
duration_s: 100
seed: 0
world:
  scene: hrc_cell
  robot: null
rig: null
cameras:
  - {name: cam_1, mount: scene, width_px: 320, height_px: 240, hfov_deg: 45, rate_hz: 30, kind: grey}
  - {name: cam_2, mount: scene, width_px: 320, height_px: 240, hfov_deg: 45, rate_hz: 30, kind: grey}
  - {name: cam_3, mount: scene, width_px: 320, height_px: 240, hfov_deg: 45, rate_hz: 30, kind: grey}
  - {name: cam_4, mount: scene, width_px: 320, height_px: 240, hfov_deg: 45, rate_hz: 30, kind: grey}
people:
  timing_jitter_s: 0.5
  speed_jitter: 0.05
  persons:
    - name: operator
      start: person_start
      start_yaw_deg: 90
      start_s: 1.0
      actions:
        # The operator keeps something of interest moving for the whole run, on every side of the table, so
        # that the best view changes from segment to segment. Heights are the carried body's origin when placed.
        - {do: walk, to: [0.1, -0.75], speed_m_s: 0.8}
        - {do: pick, body: ball}
        - {do: walk, to: [-1.1, -0.8], speed_m_s: 0.7}
        - {do: walk, to: [-1.1, 0.2], speed_m_s: 0.7}
        - {do: place, to: [-0.6, 0.1], height_m: 0.86}
        - {do: walk, to: [-0.3, 0.75], speed_m_s: 0.8}
        - {do: pick, body: green_box}
        - {do: walk, to: [-1.2, 1.2], speed_m_s: 0.7}
        - {do: walk, to: [1.1, 1.2], speed_m_s: 0.7}
        - {do: walk, to: [1.1, 0.2], speed_m_s: 0.7}
        - {do: place, to: [0.6, 0.15], height_m: 0.84}
        - {do: raise_hand, duration_s: 1.5}
        - {do: walk, to: [0.05, -0.75], speed_m_s: 0.8}
        - {do: pick, body: target_brick}
        - {do: walk, to: [1.2, -1.1], speed_m_s: 0.7}
        - {do: walk, to: [1.2, 0.9], speed_m_s: 0.7}
        - {do: walk, to: [-0.6, 1.1], speed_m_s: 0.7}
        - {do: place, to: [-1.2, 0.5], height_m: 0.09}
        - {do: walk, to: [-0.6, 0.75], speed_m_s: 0.8}
        - {do: pick, body: ball}
        - {do: walk, to: [-1.2, -1.1], speed_m_s: 0.8}
        - {do: walk, to: [1.2, -1.1], speed_m_s: 0.8}
        - {do: walk, to: [1.1, -0.2], speed_m_s: 0.7}
        - {do: place, to: [0.55, -0.2], height_m: 0.86}
        - {do: walk, to: [1.1, 0.3], speed_m_s: 0.8}
        - {do: pick, body: green_box}
        - {do: walk, to: [1.2, -1.2], speed_m_s: 0.8}
        - {do: walk, to: [-1.2, -1.2], speed_m_s: 0.8}
        - {do: walk, to: [-1.2, 1.0], speed_m_s: 0.8}
        - {do: walk, to: [-0.5, 0.75], speed_m_s: 0.7}
        - {do: place, to: [-0.5, 0.2], height_m: 0.84}
        - {do: walk, to: [-1.2, 0.9], speed_m_s: 0.8}
        - {do: pick, body: target_brick}
        - {do: walk, to: [0.0, 1.2], speed_m_s: 0.8}
        - {do: walk, to: [1.2, 1.2], speed_m_s: 0.8}
        - {do: walk, to: [1.2, -1.0], speed_m_s: 0.8}
        - {do: walk, to: [0.3, -0.75], speed_m_s: 0.7}
        - {do: place, to: [0.05, -0.22], height_m: 0.89}
        - {do: walk, to: [0.6, -0.75], speed_m_s: 0.8}
        - {do: pick, body: ball}
        - {do: walk, to: [1.25, -1.2], speed_m_s: 0.9}
        - {do: walk, to: [1.25, 1.2], speed_m_s: 0.9}
        - {do: walk, to: [-1.25, 1.2], speed_m_s: 0.9}
        - {do: walk, to: [-1.25, -1.2], speed_m_s: 0.9}
        - {do: walk, to: [-0.3, -0.8], speed_m_s: 0.9}
        - {do: place, to: [-0.2, -0.1], height_m: 0.86}
        - {do: walk, to: [-0.5, 0.75], speed_m_s: 0.8}
        - {do: pick, body: green_box}
        - {do: walk, to: [-1.2, 1.2], speed_m_s: 0.8}
        - {do: walk, to: [0.5, 1.2], speed_m_s: 0.8}
        - {do: place, to: [0.3, 0.3], height_m: 0.84}
        - {do: walk, to: [-0.2, -0.75], speed_m_s: 0.8}
        - {do: pick, body: ball}
        - {do: walk, to: [-1.25, -1.2], speed_m_s: 0.9}
        - {do: walk, to: [-1.25, 1.2], speed_m_s: 0.9}
        - {do: walk, to: [1.25, 1.2], speed_m_s: 0.9}
        - {do: walk, to: [1.25, -1.2], speed_m_s: 0.9}
        - {do: walk, to: [0.0, -0.8], speed_m_s: 0.9}
        - {do: place, to: [0.0, -0.15], height_m: 0.86}
        - {do: loiter, duration_s: 12.0, radius_m: 0.6, speed_m_s: 0.6}
        - {do: walk, to: [1.5, -1.5], speed_m_s: 1.0}
        - {do: turn, face_camera: cam_1}
selection:
  method: feature_lifetime   # paper 001: SIFT, FLANN + ratio test, lifetime > 2 frames, speed > 2 px/frame
  main_camera: cam_1
  params:
    segment_s: 2.0
    template_path: textures/target_brick_template.png
oracle:
  # Tracking: what a person watching the cell follows: the operator and the things they move.
  objects: [person.operator, ball, green_box, target_brick]
  template_object: target_brick
scorer: camera_select
criteria:
  - {metric: segments, success: ">= 50"}
  # The oracle's best view is spread over all four cameras (seed 0: 16, 12, 12 and 10 segments), so always keeping
  # one camera agrees on about a third of the segments and a random pick on a quarter (top 2: a half).
  - {metric: top1_agreement, success: ">= 0.55", acceptable: ">= 0.45"}
  - {metric: top2_agreement, success: ">= 0.8", acceptable: ">= 0.7"}
  # Identification runs and is reported (identification_*), but has no bound: at 320 x 240 the crate covers 2-3 %
  # of an image and SIFT finds about one template match per frame in every camera, so its ranking is near chance.
  - {metric: identification_segments_scored, success: ">= 45"}
  - {metric: frames_ratio_min, success: ">= 1.0"}
