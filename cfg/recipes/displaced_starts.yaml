# A third of the episodes start with the box at rest on the table shifted up to 5 cm forwards or
# back, 8 cm sideways and turned up to 0.5 rad about the vertical: where a box lost from the hands
# lands. Iteration 9399, never trained so, reached 1.5 goals per repose episode from such starts
# against 5.0 from rest, and a quarter of its episodes lose the box and never grasp it again
# (docs/results.md, fifty-seventh session). Use beside cfg/recipes/bimanual_lift.yaml: the task's
# placeholder for this event sits before hands_on_object, whose held starts still place the box
# themselves. env.events.object_displaced.params.fraction=1.0 evaluates a policy from such starts.
env:
  events:
    object_displaced:
      func: reset_object_pose_uniform
      mode: reset
      params:
        object_name: object
        fraction: 0.33
        pose_range: {x: [-0.05, 0.05], y: [-0.08, 0.08], yaw: [-0.5, 0.5]}
