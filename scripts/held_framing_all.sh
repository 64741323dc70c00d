#!/bin/bash
# Held framing on every shipped framing scenario (docs/benchmarks.md, "Held framing"):
#   scripts/held_framing_all.sh OUT_DIR TOL ANT [MOTION] [HOST_BINARY]
# TOL, ANT, MOTION as scripts/scenario_variant.py (-1 -1: the scenarios as shipped); each run
# is decomposed by scripts/held_framing_decompose.py. Run from the repository root.
set -e
out=$1; tol=$2; ant=$3; motion=${4:-}; bin=${5:-build/host/dronecine-host}
mkdir -p "$out"
for n in default two_drones three_drones four_drones run_stop_turn looped_bvh; do
  python3 scripts/scenario_variant.py $n $tol $ant "$out/$n.json" $motion
  nice -n 5 "$bin" run "$out/$n.json" -o "$out/$n" --quiet > "$out/$n.log" 2>&1 || echo "$n: run exit status $?"
  echo "== $n"
  python3 scripts/held_framing_decompose.py "$out/$n.json" "$out/$n"
done
