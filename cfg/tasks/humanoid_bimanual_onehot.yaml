# The paper's baseline: the same tasks, but the policy sees a one-hot task id and the object's
# dimensions instead of the contact states (indicators, locations, time left, contact error).
base: humanoid_bimanual.yaml
name: Humanoid-Bimanual-OneHot
description: Baseline of Humanoid-Bimanual with a one-hot task id instead of contact goals
env:
  observations:
    policy:
      terms:
        contact_indicators: null
        contact_locations: null
        time_left: null
        contact_error: null
        task_id: {func: task_one_hot, params: {command_name: object_pose}}
        object_size: {func: object_size, params: {object_name: object}}
