# Single-gait baseline of the paper: everything as Quadruped-MultiGait but only the crawl gait.
base: quadruped_multigait.yaml
name: Quadruped-Crawl
description: Single-gait baseline, crawl contact plans only
env:
  commands:
    contact_goal:
      params:
        gaits: [crawl]
