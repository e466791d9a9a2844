# Reorient only: make and break contact to turn the box 45 degrees about the vertical each time.
base: humanoid_bimanual.yaml
name: Humanoid-Bimanual-Reorient
description: G1-class humanoid turns a box on the table by 45 degrees per contact
env:
  commands:
    object_pose:
      params:
        tasks: [reorient]
