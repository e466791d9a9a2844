# Single-gait baseline of the paper: everything as Quadruped-MultiGait but only the bound gait.
base: quadruped_multigait.yaml
name: Quadruped-Bound
description: Single-gait baseline, bound contact plans only
env:
  commands:
    contact_goal:
      params:
        gaits: [bound]
