#!/usr/bin/env bash
# Builds and runs every benchmark in tests/bench/ (Release), 5 repetitions each, reporting
# medians. Usage: scripts/bench.sh [FILTER]   (FILTER: a benchmark executable name part)
# The hour-long soak runs only as scripts/bench.sh soak (DC_SOAK_SECONDS shortens it).
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
DC_BUILD_TYPE=Release bash "$here/scripts/build.sh"
cd "${DC_BUILD_DIR:-$here/build}/tests/bench"
for exe in ./bench_*; do
  [ -x "$exe" ] || continue
  case "$exe" in *"${1:-}"*) ;; *) continue ;; esac
  echo "== $exe"
  if [[ "$exe" == *bench_soak* ]]; then
    # One simulated hour is the measurement itself: run once, and only when asked by name.
    [[ "${1:-}" == *soak* ]] && "$exe"
    continue
  fi
  "$exe" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true --benchmark_min_time=0.2
done
