#!/bin/bash
# The paper's bimanual evaluation for one or more policies: in-distribution (training ranges),
# out-of-distribution poses (the paper's evaluation ranges), reorientation with a 0.15 rad goal
# threshold, and unseen cylinder and sphere objects on the evaluation ranges and in the
# reorientation (a policy tuned on the box can lose the other shapes unseen); each row one task
# only (a policy of both tasks then has over 1000 episodes of each); all at once through
# gpu_evals.sh (1024 envs x 1050 steps: one 20 s episode per env, over 1000 episodes each).
#
#   bash benchmarks/bimanual_evals.sh TASK[.LABEL]=CHECKPOINT [TASK[.LABEL]=CHECKPOINT ...]
#   bash benchmarks/bimanual_evals.sh Humanoid-Bimanual=checkpoints/Humanoid-Bimanual.pt \
#        Humanoid-Bimanual-OneHot=checkpoints/Humanoid-Bimanual-OneHot.pt
#   bash benchmarks/bimanual_evals.sh Humanoid-Bimanual.new=NEW.pt Humanoid-Bimanual.old=OLD.pt   # one task twice
#   EXTRA="env.actions.arms.params.gravity_compensation=true" bash benchmarks/bimanual_evals.sh ...
# EXTRA: overrides added to every evaluation (the settings a policy was trained with).
set -uo pipefail
# Precompiled warp kernels, when carried (benchmarks/warp_aot.py).
source "$(dirname "$0")/gpu_kernels.sh"
P=env.commands.object_pose.params
OOD="$P.pos_range.x=[0.0,0.2] $P.pos_range.y=[-0.3,0.3] $P.pos_range.z=[0.05,0.4]"
OOD="$OOD $P.rot_range.roll=[-1.2,1.2] $P.rot_range.pitch=[-1.2,1.2] $P.rot_range.yaw=[-1.2,1.2]"
O=env.scene.objects.object
SPECS=()
for PAIR in "$@"; do
  # NAME names the results (NAME_train, ...); a .LABEL after the task tells two checkpoints of one task apart.
  NAME=${PAIR%%=*}; TASK=${NAME%%.*}; CKPT="${PAIR#*=} ${EXTRA:-}"
  SPECS+=("${NAME}_train $TASK $CKPT $P.tasks=[repose]"
          "${NAME}_ood $TASK $CKPT $OOD $P.tasks=[repose]"
          "${NAME}_reorient015 $TASK $CKPT $P.tasks=[reorient] $P.rot_threshold=0.15"
          "${NAME}_cylinder_ood $TASK $CKPT $OOD $P.tasks=[repose] $O.shape=cylinder $O.size=[0.1,0.23]"
          "${NAME}_sphere_ood $TASK $CKPT $OOD $P.tasks=[repose] $O.shape=sphere $O.size=[0.1] env.terminations.object_tipped=null"
          "${NAME}_cylinder_reorient015 $TASK $CKPT $P.tasks=[reorient] $P.rot_threshold=0.15 $O.shape=cylinder $O.size=[0.1,0.23]"
          "${NAME}_sphere_reorient015 $TASK $CKPT $P.tasks=[reorient] $P.rot_threshold=0.15 $O.shape=sphere $O.size=[0.1] env.terminations.object_tipped=null")
done
PARALLEL=${PARALLEL:-${#SPECS[@]}} bash "$(dirname "$0")/gpu_evals.sh" "${STEPS:-1050}" "${SPECS[@]}"
