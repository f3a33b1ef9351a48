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
  of 50 as second best. A visitor, who is no object of interest, loiters by the north fence for most of the run:
  moving clutter in the far views of cam_1 and cam_4, which the lifetime and speed filter has to keep out. By its
  own numbers the filter cannot keep all of it out: the visitor's trunk moves at about 1.9 px/frame there, just under
  the 2 px/frame speed threshold, and the legs faster, so their stable features count as tracking; how much that
  costs the ranking is the finding.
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
    # Not an object of interest (not in oracle.objects): someone watching the work from the north fence, outside
    # the operator's round (|x| <= 1.25 m, |y| <= 1.2 m). From there they are in the far background of cam_1 and
    # cam_4 (about 4 m away, the upper body above the top of those images) and out of cam_2's and cam_3's. They
    # stand still until their start, loiter for 80 of the 100 s at the operator's own loitering pace (0.6 m/s: about
    # 2 px/frame for the trunk at 4 m with these cameras' 386 px focal length, the limbs faster), then stand still.
    # Listed after the operator, so the operator's timing jitter and random walk are drawn as before.
    - name: visitor
      start: [0.0, 1.65]
      start_yaw_deg: -90
      start_s: 4.0
      actions:
        - {do: loiter, duration_s: 80.0, radius_m: 0.25, speed_m_s: 0.6}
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
  # Set from paper 001 before any run with the visitor or the k-means tree: the paper's method agreed with a human
  # on 18 of 50 segments as first best and 14 as second best (32 of 50 in the first two). Acceptable is matching the
  # paper (18/50 = 0.36, 32/50 = 0.64); success is doing better than it, by at least one segment of 50 (19/50 =
  # 0.38, 33/50 = 0.66): one segment is the smallest step the paper's own count can resolve. The oracle's best view is
  # spread over all four cameras, so always keeping one camera agrees on about a third of the segments and a
  # random pick on a quarter (top 2: a half).
  - {metric: top1_agreement, success: ">= 0.38", acceptable: ">= 0.36"}
  - {metric: top2_agreement, success: ">= 0.66", acceptable: ">= 0.64"}
  # Identification: the paper reports no agreement count for it, only that the video selected by identification
  # "does not fail to display the green box": every segment. So identification_shows_target (the method's first
  # camera shows the template object, of the segments where some camera does) is bounded at 1.0 with no looser
  # level (the paper states none); identification_top1/top2_agreement are reported without a bound. Read
  # identification_shows_target beside identification_shows_target_chance (a random pick's expectation): when the
  # crate is in every view, any choice shows it.
  - {metric: identification_shows_target, success: ">= 1.0"}
  - {metric: identification_segments_scored, success: ">= 45"}
  - {metric: frames_ratio_min, success: ">= 1.0"}
