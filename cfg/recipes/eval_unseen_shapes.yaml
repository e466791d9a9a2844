# Evaluations during training of a Humanoid-Bimanual policy on the objects it never trains on: the
# cylinder's and the sphere's reorientation at the 0.15 rad goal threshold (benchmarks/bimanual_evals.sh's
# *_reorient015 rows on fewer envs), every 200 iterations, logged under Eval/<name>/ in
# the run's tensorboard log with one line each in the progress. Box-only training loses the
# cylinder's turns without a sign in its own rollouts (docs/results.md, fiftieth to fifty-third
# sessions). Add it to a run as a trailing argument:
#   python train.py --task Humanoid-Bimanual --checkpoint CKPT --as_trained cfg/recipes/eval_unseen_shapes.yaml
# Each evaluation's overrides apply on top of the run's own settings (its recipes and overrides);
# its episodes start with the object at rest on the table, whatever share of training's start held.
# 1050 steps: every env ends its 1000-step episode, so the episode means are over all episodes, not
# only those cut short by a tip or a drop (at 600 steps the cylinder's goals per episode and tipped
# share were the tipped episodes' alone: 0 and 93-97%). Cost on an H200 shared by two 4096-env
# training jobs: 512 envs x 600 steps took 11-14 s per evaluation (docs/results.md, fifty-fourth
# session), so about 20-25 s each at 1050.
agent:
  evaluations:
    cylinder_reorient:
      every: 200
      num_envs: 512
      steps: 1050
      overrides:
        - env.commands.object_pose.params.tasks=[reorient]
        - env.events.hands_on_object.params.fraction=0.0  # from rest (a lifting run starts some held)
        - env.commands.object_pose.params.rot_threshold=0.15
        - env.scene.objects.object.shape=cylinder
        - env.scene.objects.object.size=[0.1,0.23]
      report: [object_rot_error_at_goal_end, goals_reached_episode_mean, Episode_Termination/object_tipped]
    sphere_reorient:
      every: 200
      num_envs: 512
      steps: 1050
      overrides:
        - env.commands.object_pose.params.tasks=[reorient]
        - env.events.hands_on_object.params.fraction=0.0  # from rest (a lifting run starts some held)
        - env.commands.object_pose.params.rot_threshold=0.15
        - env.scene.objects.object.shape=sphere
        - env.scene.objects.object.size=[0.1]
        - env.terminations.object_tipped=null
      report: [object_rot_error_at_goal_end, goals_reached_episode_mean, Episode_Termination/object_dropped]
