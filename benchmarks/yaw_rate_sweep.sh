#!/bin/bash
# Contact tracking of a Quadruped-MultiGait policy against the yaw rate of curved plans: per gait
# and per band of |yaw rate| (rad/s), one play.py evaluation (every env on a curved plan, yaw
# rates drawn in the band), then one table row from its JSON.
#
#   bash benchmarks/yaw_rate_sweep.sh CHECKPOINT OUT_DIR [NUM_ENVS [GAITS [BANDS]]]
#   bash benchmarks/yaw_rate_sweep.sh checkpoints/Quadruped-MultiGait.pt sweep 256 "crawl trot"
#
# The bands are the plans' actual yaw rates: max_stance_turn is off here (by default the task scales
# each gait's rates down). Trailing settings come from the environment: DEVICE (default cpu), STEPS
# (default 800: every env ends one 15 s episode), and EXTRA, more key=value overrides for every run.
set -euo pipefail
CK=$1; DIR=$2; N=${3:-256}; GAITS=${4:-"trot pace bound jump crawl"}
BANDS=${5:-"0.0,0.5 0.5,1.0 1.0,1.57 1.57,2.36 2.36,3.14159"}
HERE=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$DIR"
METRICS=hamming_distance,hamming_distance_per_command,contact_location_error,fall_rate,episodes
echo "| gait | yaw rate (rad/s) | $(echo $METRICS | sed 's/,/ | /g') |"
echo "|---|---|$(echo $METRICS | sed 's/[^,]*/---:/g; s/,/|/g')|"
for G in $GAITS; do
  for B in $BANDS; do
    J="$DIR/${G}_yaw_${B/,/-}.json"
    python "$HERE/../play.py" --task Quadruped-MultiGait --checkpoint "$CK" --num_envs "$N" --steps "${STEPS:-800}" \
      --device "${DEVICE:-cpu}" --json "$J" env.observations.policy.enable_corruption=false \
      "env.commands.contact_goal.params.gaits=[$G]" env.commands.contact_goal.params.curved_fraction=1.0 \
      "env.commands.contact_goal.params.yaw_rate=[$B]" env.commands.contact_goal.params.max_stance_turn=null \
      ${EXTRA:-} > "${J%.json}.log" 2>&1
    ROW=$(python "$HERE/results_table.py" "$J" --metrics "$METRICS" | tail -1 | sed 's/^| all | //')
    echo "| $G | ${B/,/ - } | $ROW"
  done
done
