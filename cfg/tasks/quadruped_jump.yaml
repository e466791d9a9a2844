# Single-gait baseline of the paper: everything as Quadruped-MultiGait but only the jump gait.
base: quadruped_multigait.yaml
name: Quadruped-Jump
description: Single-gait baseline, jump contact plans only
env:
  commands:
    contact_goal:
      params:
        gaits: [jump]
