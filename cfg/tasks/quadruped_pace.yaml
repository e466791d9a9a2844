# Single-gait baseline of the paper: everything as Quadruped-MultiGait but only the pace gait.
base: quadruped_multigait.yaml
name: Quadruped-Pace
description: Single-gait baseline, pace contact plans only
env:
  commands:
    contact_goal:
      params:
        gaits: [pace]
