# One bimanual policy from two specialists (contact_explicit/rl/distillation.py): the lifting policy
# teaches the repose envs, the box-turning policy of the thirty-sixth session the reorient envs,
# and the student starts from the lifting policy. Add it after the recipe the student trains on
# (--checkpoint continues the run's iteration count and curriculum; --init_from restarts them):
#   python train.py --task Humanoid-Bimanual --checkpoint checkpoints/Humanoid-Bimanual-crot1-it5742.pt \
#       --max_iterations 6042 cfg/recipes/bimanual_lift.yaml cfg/recipes/bimanual_distill.yaml
# Its checkpoints are policy checkpoints: play them with g1_damped_arms.yaml, and resume PPO from
# them with bimanual_lift.yaml (after --init_from, which records no rate, with
# agent.algorithm.learning_rate at a late run's rate, e.g. 1.0e-5).
env:
  observations:
    # Each env's task, one-hot in the command's order (repose, reorient): the teacher's route. No
    # saved network reads it.
    task: {terms: {task: {func: task_one_hot, params: {command_name: object_pose}}}}
agent:
  # rsl-rl's Distillation kwargs (the task's PPO settings are ignored): four passes over each rollout,
  # back-propagated through 12 steps at a time (eight optimizer steps per iteration).
  algorithm: {class_name: "contact_explicit.rl.distillation:PolicyDistillation", learning_rate: 5.0e-4,
              num_learning_epochs: 4, gradient_length: 12, max_grad_norm: 1.0, loss_type: mse}
  teacher:
    class_name: "contact_explicit.rl.distillation:TaskRoutedTeacher"
    route_group: task
    # One checkpoint per column of the route: repose, reorient. Iteration 1359 turns the box on these
    # damped arms though trained on the undamped ones (98% of its turns; thirty-eighth session).
    checkpoints: [checkpoints/Humanoid-Bimanual-crot1-it5742.pt, checkpoints/Humanoid-Bimanual-rsi-it1359.pt]
