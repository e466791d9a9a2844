# Single-gait baseline of the paper: everything as Quadruped-MultiGait but only the trot gait.
base: quadruped_multigait.yaml
name: Quadruped-Trot
description: Single-gait baseline, trot contact plans only
env:
  commands:
    contact_goal:
      params:
        gaits: [trot]
