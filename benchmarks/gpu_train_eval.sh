#!/bin/bash
# Train a task for a wall-clock budget, keep only the newest checkpoint (full, to resume; slim, to
# commit), then evaluate it; every result lands flat under $OUT (the GPU machine's return folder)
# or ./out elsewhere. Made for the device tool's 10-minute calls: a second call continues with
# RESUME=path/to/model_N.pt.
#
#   bash benchmarks/gpu_train_eval.sh TASK NUM_ENVS TRAIN_SECONDS [EVAL_STEPS (0: none)] [key=value ...]
#   RESUME=.resume/model_500.pt bash benchmarks/gpu_train_eval.sh Quadruped-MultiGait 8192 480
# key=value overrides apply to training and evaluation; EVAL_OVERRIDES="k=v ..." to evaluation only.
set -uo pipefail
# Precompiled warp kernels, when carried (benchmarks/warp_aot.py).
source "$(dirname "$0")/gpu_kernels.sh"
TASK=$1; NUM_ENVS=$2; SECONDS_BUDGET=$3; EVAL_STEPS=${4:-1000}; shift $(( $# < 4 ? $# : 4 ))
OUT=${OUT:-out}; mkdir -p "$OUT"
RESUME_ARGS=(); [ -n "${RESUME:-}" ] && RESUME_ARGS=(--checkpoint "$RESUME")
# SIGINT lets the run end between iterations; checkpoints are written atomically every save_interval.
timeout -s INT "$SECONDS_BUDGET" python train.py --task "$TASK" --num_envs "$NUM_ENVS" --log_root "$OUT/logs" \
  "${RESUME_ARGS[@]}" agent.save_interval=50 "$@" 2>&1 | grep --line-buffered "^\[$TASK\]\|rror\|resumed\|interrupted" \
  | tee "$OUT/train_$TASK.log" | awk 'NR % 25 == 1'
RUN=$(ls -d "$OUT/logs/$TASK"/*/ | sort | tail -1)
LAST=$(ls "$RUN"model_*.pt | sed 's/.*model_\([0-9]*\)\.pt$/\1 &/' | sort -n | tail -1 | cut -d' ' -f2)
cp "$LAST" "$OUT/$TASK.pt" && cp "$RUN"events.out.tfevents.* "$OUT/" 2>/dev/null
rm -rf "$OUT/logs"
echo "checkpoint: $LAST"
# EVAL_STEPS=0: no evaluation here (evaluate the returned checkpoint elsewhere, e.g. on the CPU).
[ "$EVAL_STEPS" -gt 0 ] || exit 0
python play.py --task "$TASK" --checkpoint "$OUT/$TASK.pt" --num_envs 1024 --steps "$EVAL_STEPS" \
  --json "$OUT/eval_$TASK.json" --save_slim "$OUT/$TASK.slim.pt" env.observations.policy.enable_corruption=false \
  "$@" ${EVAL_OVERRIDES:-} 2>&1 | tail -120
