#!/bin/bash
# Which part of the repose targets makes a bimanual policy's pose error: the policy evaluated on the
# training ranges as they are (base), then with one part of the targets taken away at a time (no
# pitch, no roll, no yaw, no rotation at all, half the pitch, no position offset beyond the 5 cm
# lift), and under other torsional frictions of the object (the hands' contact patch,
# cfg/recipes/palm_friction.yaml): evaluation only, the policy unchanged; repose only, through
# gpu_evals.sh (1024 envs x 1050 steps, over 1000 episodes a row).
#
#   bash benchmarks/repose_ablation.sh CHECKPOINT [key=value ...]
#   bash benchmarks/repose_ablation.sh checkpoints/Humanoid-Bimanual-palm-fixed-gpu-it8746.pt cfg/recipes/g1_damped_arms.yaml
# TASK (default Humanoid-Bimanual); FRICTION (default 2.0,0.02,0.0001): the object's friction of the
# other rows; TORSIONS (default "0.005 0.04 0.08"): the torsional frictions of the friction rows.
set -uo pipefail
CKPT=$1; shift
P=env.commands.object_pose.params; R=$P.rot_range; O=env.scene.objects.object
FRICTION=${FRICTION:-2.0,0.02,0.0001}; SLIDE=${FRICTION%%,*}; ROLL=${FRICTION##*,}
C="${TASK:-Humanoid-Bimanual} $CKPT $* $P.tasks=[repose]"
SPECS=("base $C $O.friction=[$FRICTION]"
       "nopitch $C $O.friction=[$FRICTION] $R.pitch=[0.0,0.0]"
       "noroll $C $O.friction=[$FRICTION] $R.roll=[0.0,0.0]"
       "noyaw $C $O.friction=[$FRICTION] $R.yaw=[0.0,0.0]"
       "norot $C $O.friction=[$FRICTION] $R.roll=[0.0,0.0] $R.pitch=[0.0,0.0] $R.yaw=[0.0,0.0]"
       "halfpitch $C $O.friction=[$FRICTION] $R.pitch=[-0.3,0.3]"
       "nopos $C $O.friction=[$FRICTION] $P.pos_range.x=[0.0,0.0] $P.pos_range.y=[0.0,0.0] $P.pos_range.z=[0.05,0.05]")
for T in ${TORSIONS:-0.005 0.04 0.08}; do
  SPECS+=("torsion$T $C $O.friction=[$SLIDE,$T,$ROLL]")
done
PARALLEL=${PARALLEL:-${#SPECS[@]}} bash "$(dirname "$0")/gpu_evals.sh" "${STEPS:-1050}" "${SPECS[@]}"
