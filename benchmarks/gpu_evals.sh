#!/bin/bash
# Run several play.py evaluations at once on one GPU and pack their JSON metrics into one file
# ($OUT/evals.tar.gz: the device tool's return folder takes at most 8 files).
#
#   bash benchmarks/gpu_evals.sh STEPS "NAME TASK CHECKPOINT [key=value ...]" ["NAME ..." ...]
#
# NAME names the result (eval_NAME.json, eval_NAME.txt). Observation noise is off
# (env.observations.policy.enable_corruption=false). Environment: PARALLEL (default 6) evaluations
# at once; NUM_ENVS (default 1024) envs each; EVAL_TIMEOUT (seconds, default none) stops one that
# overruns; METRICS (comma-separated) picks the summary's columns.
set -uo pipefail
# Precompiled warp kernels, when carried (benchmarks/warp_aot.py).
source "$(dirname "$0")/gpu_kernels.sh"
STEPS=$1; shift
OUT=${OUT:-out}; PARALLEL=${PARALLEL:-6}; DIR=${EVAL_DIR:-/tmp/ce_evals}
mkdir -p "$OUT" "$DIR"; rm -f "$DIR"/eval_* "$DIR/specs.txt"
for SPEC in "$@"; do
  read -r -a ARGS <<< "$SPEC"
  NAME=${ARGS[0]}
  while [ "$(jobs -rp | wc -l)" -ge "$PARALLEL" ]; do wait -n; done
  echo "eval $NAME: ${ARGS[*]:1}" >> "$DIR/specs.txt"
  timeout "${EVAL_TIMEOUT:-0}" python play.py --task "${ARGS[1]}" --checkpoint "${ARGS[2]}" \
    --num_envs "${NUM_ENVS:-1024}" --steps "$STEPS" --json "$DIR/eval_$NAME.json" \
    env.observations.policy.enable_corruption=false "${ARGS[@]:3}" \
    > "$DIR/eval_$NAME.txt" 2>&1 &
done
wait
for SPEC in "$@"; do
  read -r -a ARGS <<< "$SPEC"
  echo "== ${ARGS[0]}"
  if [ -f "$DIR/eval_${ARGS[0]}.json" ]; then
    python benchmarks/results_table.py "$DIR/eval_${ARGS[0]}.json" ${METRICS:+--metrics "$METRICS"} 2>&1 | sed 2d
  else tail -5 "$DIR/eval_${ARGS[0]}.txt"; fi
done
tar -czf "$OUT/evals.tar.gz" -C "$DIR" $(cd "$DIR" && ls eval_* specs.txt)
