# yaml-language-server: $schema=../schemas/suite.schema.json
name: full
description: Every scenario at its own settings (full length and resolution), seeds 0-4.
seeds: [0, 1, 2, 3, 4]
runs:
  - scenario: drive/office_loop
  - scenario: camera_switch/static_block
  - scenario: camera_switch/static_block_hand
  - scenario: camera_switch/dynamic_forward
  - scenario: camera_switch/dynamic_forward_stop
  - scenario: camera_select/hrc_testbed
  - scenario: recognition/orbits
  # Ablation: eq. 2 normalised by the paper's d_max (the database's largest distance: uniform likelihoods over the K).
  - scenario: recognition/orbits
    set: [recognition.method.normaliser=database]
  - scenario: recognition/room5
  - scenario: recognition/active
  # The same budget and route, always forward: what the active choice of direction is compared with.
  - scenario: recognition/active
    set: [recognition.drive=forward]
