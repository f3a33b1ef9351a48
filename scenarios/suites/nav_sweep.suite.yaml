# yaml-language-server: $schema=../schemas/suite.schema.json
name: nav_sweep
description: |
  Navigation changes compared over many trajectories: the closed loop is not robust to a change of trajectory (one
  change anywhere moves every later decision), so one 20-minute run of a seed says little about a change. Six
  5-minute explorations (seeds 0-5) of nav/explore; sum the collisions, the seconds in contact, the goals reached
  and given up and the distance driven over the six (`rigbench batch nav_sweep --workers 2`, 6.5 minutes on 2
  cores). The README's navigation finding gives these sums for each change tried.
seeds: [0, 1, 2, 3, 4, 5]
runs:
  # The paper's criterion (no collision) and the frames; explored area, map and trajectory criteria need the full
  # 20 minutes and are left to nav/explore itself.
  - scenario: nav/explore
    set:
      - duration_s=300
      - 'criteria=[{metric: frames_ratio_min, success: ">= 1.0"}, {metric: collisions, success: "<= 0"}]'
