# The settings the lifting bimanual policy was trained with (checkpoints/Humanoid-Bimanual-crot1-it5742.pt,
# warm-started through iterations 1359 -> 1683 -> 3534 -> 4219 -> 5742; docs/results.md, thirty-sixth to
# forty-fifth sessions), for any Humanoid-Bimanual task, the one-hot baseline included:
#   python train.py --task Humanoid-Bimanual --checkpoint checkpoints/Humanoid-Bimanual-crot1-it5742.pt \
#       cfg/recipes/bimanual_lift.yaml
# Training only: for play and evaluation use g1_damped_arms.yaml (the held starts below would change
# what an evaluation measures).
base: g1_damped_arms.yaml
env:
  events:
    # A quarter of the episodes start as repose with the box squeezed between the hands, 5 cm up:
    # reference-state starts for the first lift.
    hands_on_object: {params: {fraction: 0.25}}
  rewards:
    # Pinning the box onto the table with 30-40 N paid as much as carrying it (thirty-sixth session).
    press_down: {weight: -0.02}
    # Each goal is worth more than holding the box still near it (fortieth session).
    goal_bonus: {weight: 250.0}
    # The repose pose term is sharper in position; reorient gets its own, gentler one, because a
    # turn shifts the box about 3 cm, which c_pos 0.15 punishes more than the turn earns
    # (thirty-ninth session).
    # c_rot 1.0 (0.3 up to iteration 3534, 0.6 up to 4219) weighs tilt more: at iteration 4219's
    # errors it pays 1 cm of position like 0.05 rad of tilt, near issue 4's ratio, where 0.3 paid it
    # like 0.125 rad; each step moved the curriculum on (0.67 -> 0.76 -> 0.83; forty-first,
    # forty-fourth and forty-fifth sessions).
    object_pose: {params: {c_pos: 0.15, c_rot: 1.0, tasks: [repose]}}
    object_pose_reorient: {func: object_pose_tracking, weight: 2.0,
                           params: {command_name: object_pose, c_pos: 0.05, eps_pos: 0.05, c_rot: 0.3,
                                    eps_rot: 0.3, tasks: [reorient]}}
