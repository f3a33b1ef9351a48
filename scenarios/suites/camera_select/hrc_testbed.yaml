name: camera_select/hrc_testbed
description: |
  Paper 001's test bed in simulation: a fenced manufacturing cell with two static robot arms, coloured bricks with
  high-contrast fiducial marks, a foam ball and a green box, watched by four fixed cameras at 30 fps. An operator
  walks round the table, carries the ball and the box from place to place and stands in front of cameras now and
  then. The run is cut into 50 segments of 2 s; paper 001's feature-lifetime method ranks the cameras per segment for
  tracking (stable moving SIFT features) and for identification (matches to the template image of the target
  brick), and the rankings are compared with the oracle's (objects of interest visible and moving; the target brick
  visible). The paper's method agreed with a human on 18 of 50 segments as first best and 14 of 50 as second best.
tags: [camera_select, paper001]
duration_s: 100
seed: 0
world:
  scene: hrc_cell
  robot: null
rig: null
cameras:
  - {name: cam_1, mount: scene, width_px: 320, height_px: 240, hfov_deg: 63.7, rate_hz: 30, kind: grey}
  - {name: cam_2, mount: scene, width_px: 320, height_px: 240, hfov_deg: 63.7, rate_hz: 30, kind: grey}
  - {name: cam_3, mount: scene, width_px: 320, height_px: 240, hfov_deg: 63.7, rate_hz: 30, kind: grey}
  - {name: cam_4, mount: scene, width_px: 320, height_px: 240, hfov_deg: 63.7, rate_hz: 30, kind: grey}
people:
  timing_jitter_s: 0.5
  speed_jitter: 0.05
  persons:
    - name: operator
      start: person_start
      start_yaw_deg: 90
      start_s: 1.0
      actions:
        # round 1: the ball from the table centre to the west end, past cam_4 and cam_1
        - {do: walk, to: [0.1, -0.75], speed_m_s: 0.8}
        - {do: pick, body: ball}
        - {do: walk, to: [-1.1, -0.8], speed_m_s: 0.7}
        - {do: walk, to: [-1.1, 0.2], speed_m_s: 0.7}
        - {do: place, to: [-0.6, 0.1], height_m: 0.86}
        - {do: stand, duration_s: 2.0}
        # round 2: the green box round the north side, in front of cam_3 and cam_2
        - {do: walk, to: [-0.3, 0.75], speed_m_s: 0.8}
        - {do: pick, body: green_box}
        - {do: walk, to: [-1.2, 1.2], speed_m_s: 0.7}
        - {do: walk, to: [1.1, 1.2], speed_m_s: 0.7}
        - {do: walk, to: [1.1, 0.2], speed_m_s: 0.7}
        - {do: place, to: [0.6, 0.15], height_m: 0.84}
        - {do: raise_hand, duration_s: 2.0}
        # round 3: the ball back east along the south side
        - {do: walk, to: [-0.6, -0.75], speed_m_s: 0.8}
        - {do: pick, body: ball}
        - {do: walk, to: [1.2, -1.1], speed_m_s: 0.7}
        - {do: stand, duration_s: 3.0}
        - {do: walk, to: [1.1, -0.2], speed_m_s: 0.7}
        - {do: place, to: [0.55, -0.2], height_m: 0.86}
        # loiter by cam_1, then carry the box west along the north side
        - {do: loiter, duration_s: 8.0, radius_m: 0.5, speed_m_s: 0.5}
        - {do: walk, to: [0.6, 0.75], speed_m_s: 0.8}
        - {do: pick, body: green_box}
        - {do: walk, to: [-0.9, 1.0], speed_m_s: 0.6}
        - {do: walk, to: [-1.2, -0.3], speed_m_s: 0.6}
        - {do: place, to: [-0.55, -0.1], height_m: 0.84}
        - {do: stand, duration_s: 2.0}
        # round 5: the ball in a wide loop round the whole table
        - {do: walk, to: [0.4, -0.75], speed_m_s: 0.8}
        - {do: pick, body: ball}
        - {do: walk, to: [1.25, -1.2], speed_m_s: 0.9}
        - {do: walk, to: [1.25, 1.2], speed_m_s: 0.9}
        - {do: walk, to: [-1.25, 1.2], speed_m_s: 0.9}
        - {do: walk, to: [-1.25, -1.2], speed_m_s: 0.9}
        - {do: walk, to: [-0.3, -0.8], speed_m_s: 0.9}
        - {do: place, to: [-0.2, -0.1], height_m: 0.86}
        - {do: walk, to: [1.5, -1.5], speed_m_s: 1.0}
        - {do: turn, face_camera: cam_1}
        - {do: stand, duration_s: 30.0}
selection:
  method: feature_lifetime   # paper 001: SIFT, FLANN + ratio test, lifetime > 2 frames, speed > 2 px/frame
  main_camera: cam_1
  params:
    segment_s: 2.0
    template_path: textures/target_brick_template.png
oracle:
  objects: [ball, green_box]
  template_object: target_brick
scorer: camera_select
criteria:
  - {metric: segments, success: ">= 50"}
  - {metric: top1_agreement, success: ">= 0.36", acceptable: ">= 0.3"}
  - {metric: top2_agreement, success: ">= 0.64", acceptable: ">= 0.55"}
  - {metric: identification_top1_agreement, success: ">= 0.5", acceptable: ">= 0.4"}
  - {metric: frames_ratio_min, success: ">= 1.0"}
