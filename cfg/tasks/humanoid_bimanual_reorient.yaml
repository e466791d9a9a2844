# Reorient only: make and break contact to turn the box 45 degrees about the vertical each time.
base: humanoid_bimanual.yaml
name: Humanoid-Bimanual-Reorient
description: G1-class humanoid turns a box on the table by 45 degrees per contact
env:
  commands:
    object_pose:
      params:
        tasks: [reorient]
  events:
    # The box starts turned U(-45, 45) degrees (all its headings, by its 90 degree symmetry): from
    # rest at heading 0 every episode's first hold would start at the one offset, and the later
    # holds, which start wherever the last turn left the box, would be learnt only mid-episode.
    object_heading: {func: reset_object_pose_uniform, mode: reset,
                     params: {object_name: object, pose_range: {yaw: [-0.785398, 0.785398]}}}
