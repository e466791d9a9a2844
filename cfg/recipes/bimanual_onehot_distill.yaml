# The one-hot baseline taught by the contact-explicit policy (contact_explicit/rl/distillation.py):
# the student (Humanoid-Bimanual-OneHot's actor, from scratch: its observations differ) acts, the
# contact-explicit policy labels every step from the contact-explicit observations, which the
# student never sees. Both then behave alike on the training tasks, so an evaluation on poses and
# shapes neither saw compares what each representation makes of them (docs/results.md, forty-seventh
# session). Add it after the recipe the student trains on:
#   python train.py --task Humanoid-Bimanual-OneHot --max_iterations 600 cfg/recipes/bimanual_lift.yaml \
#       cfg/recipes/bimanual_onehot_distill.yaml
# PPO resumes its checkpoints with bimanual_lift.yaml (their critic is the teacher's; give the
# rate and entropy of a late run, e.g. agent.algorithm.learning_rate=1.0e-5).
base: bimanual_distill.yaml
env:
  observations:
    task: null   # one teacher for both tasks: no route
    # Humanoid-Bimanual's policy group, noise-free: the labels come from the state as it is.
    teacher: {copy_of: "../tasks/humanoid_bimanual.yaml#env.observations.policy", enable_corruption: false}
  curriculum:
    # The teacher's targets: its curriculum stood at 0.75 of the ranges (0.748 at iteration 6712).
    # A student from scratch reaches no goal at first and would stay at the curriculum's first, tiny
    # ranges; starting (and staying) at 0.75 or above, it is taught where its teacher trained.
    repose_ranges: {params: {start: 0.75}}
agent:
  obs_groups: {teacher: [teacher]}
  # The student explores as little as its teacher acts noisily (std 0.02-0.28 per joint at
  # iteration 6712), not at PPO's starting 1.0, so DAgger visits the states the teacher leads to.
  actor: {distribution_cfg: {init_std: 0.2}}
  algorithm: {critic_from: checkpoints/Humanoid-Bimanual-distill-gpu-it6712.pt}
  teacher:
    checkpoints: [checkpoints/Humanoid-Bimanual-distill-gpu-it6712.pt]
