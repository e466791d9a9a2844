#!/bin/bash
# Train one or several tasks at once on one GPU for a wall-clock budget, and pack the results for
# the device tool's return folder, which takes at most 8 files: per task one full checkpoint and
# its slim copy (networks only, to carry to a fresh machine, see docs/experiments.md), plus one
# logs.tar.gz. The processes share the GPU by time slicing: that fills the gaps a small job leaves,
# but how much depends on the card: two 4096-env Humanoid-Bimanual jobs together made no more env
# steps than one alone on an H100, 1.5 times as many on an H200 (docs/benchmarks.md).
#
#   bash benchmarks/gpu_jobs.sh SECONDS "TASK NUM_ENVS [key=value ...]" ["TASK NUM_ENVS ..." ...]
#
# A job is named by its task, or TASK.LABEL to run one task in several variants at once, e.g.
# "Quadruped-MultiGait.delta005 8192 env.commands.contact_goal.params.delta=0.05"; its files carry
# that name. Each job resumes from $STATE/NAME.pt when an earlier call on the same (warm) machine
# left one there, else from $INIT/NAME.pt or $INIT/TASK.pt when INIT names a folder that has one
# (e.g. INIT=checkpoints for the committed checkpoints), else starts fresh; it leaves its newest
# checkpoint in $STATE/NAME.pt for the next call. STATE defaults to /tmp/ce_state (/tmp survives
# between calls while warm). A full checkpoint (13.5 MB, Adam state included) is too large to
# carry beside either staging half, so it travels split in two, one half per call
# (docs/experiments.md): $STATE/NAME.pt.part0 and $STATE/NAME.pt.part1, when both are there, are
# joined into $STATE/NAME.pt first.
set -uo pipefail
# Precompiled warp kernels, when carried (benchmarks/warp_aot.py).
source "$(dirname "$0")/gpu_kernels.sh"
SECONDS_BUDGET=$1; shift
OUT=${OUT:-out}; STATE=${STATE:-/tmp/ce_state}; INIT=${INIT:-}
mkdir -p "$OUT" "$STATE"
HERE=$(cd "$(dirname "$0")" && pwd)
PIDS=(); NAMES=()
for JOB in "$@"; do
  read -r -a ARGS <<< "$JOB"
  NAME=${ARGS[0]}; TASK=${NAME%%.*}; NAMES+=("$NAME")
  if [ -f "$STATE/$NAME.pt.part0" ] && [ -f "$STATE/$NAME.pt.part1" ]; then
    cat "$STATE/$NAME.pt.part0" "$STATE/$NAME.pt.part1" > "$STATE/$NAME.pt.tmp" \
      && mv "$STATE/$NAME.pt.tmp" "$STATE/$NAME.pt" && rm -f "$STATE/$NAME.pt.part"[01]
  fi
  RESUME=""
  if [ -f "$STATE/$NAME.pt" ]; then RESUME="$STATE/$NAME.pt"
  elif [ -n "$INIT" ] && [ -f "$INIT/$NAME.pt" ]; then RESUME="$INIT/$NAME.pt"
  elif [ -n "$INIT" ] && [ -f "$INIT/$TASK.pt" ]; then RESUME="$INIT/$TASK.pt"; fi
  echo "job $NAME: ${ARGS[*]:1} resume=${RESUME:-none}"
  rm -rf "$STATE/run_$NAME"
  # Jobs resuming from $STATE read the checkpoint before writing a new one under their own folder.
  OUT="$STATE/run_$NAME" RESUME="$RESUME" bash "$HERE/gpu_train_eval.sh" "$TASK" "${ARGS[1]}" \
    "$SECONDS_BUDGET" 0 "${ARGS[@]:2}" > "$STATE/job_$NAME.txt" 2>&1 &
  PIDS+=($!)
done
for PID in "${PIDS[@]}"; do wait "$PID"; done
for NAME in "${NAMES[@]}"; do
  TASK=${NAME%%.*}; RUN="$STATE/run_$NAME"
  echo "== $NAME"; tail -8 "$STATE/job_$NAME.txt"
  if [ -f "$RUN/$TASK.pt" ]; then
    mv "$RUN/$TASK.pt" "$STATE/$NAME.pt" && cp "$STATE/$NAME.pt" "$OUT/$NAME.pt"
    # The networks alone (a third of the size): small enough to carry to a fresh machine.
    python -c "import sys; from contact_explicit.rl.runner import save_slim_checkpoint as s; s(*sys.argv[1:])" \
      "$STATE/$NAME.pt" "$OUT/$NAME.slim.pt"
  fi
done
# Logs of every job (progress lines, tensorboard events) in one file.
tar -czf "$OUT/logs.tar.gz" -C "$STATE" $(cd "$STATE" && ls -d run_* job_*.txt 2>/dev/null)
