# Repose only: hold two opposite faces and track object poses in the air.
base: humanoid_bimanual.yaml
name: Humanoid-Bimanual-Repose
description: G1-class humanoid lifts a box with both hands and tracks target poses in the air
env:
  commands:
    object_pose:
      params:
        tasks: [repose]
