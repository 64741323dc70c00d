#!/usr/bin/env bash
# The sanitizer and fuzzing part of CI (scripts/test.sh calls it). One clang build in
# build-fuzz/ (or $DC_FUZZ_BUILD_DIR) with AddressSanitizer + UndefinedBehaviorSanitizer and
# libFuzzer coverage: the whole ctest suite runs under the sanitizers, then every harness of
# tests/fuzz runs for DC_FUZZ_SECONDS (default 20) from its seeds and regression inputs.
# Any sanitizer report, broken invariant, slow input (> 10 s) or runaway allocation fails it.
#
#   bash scripts/fuzz.sh                         # CI: suite + 20 s per harness
#   DC_FUZZ_SECONDS=14400 bash scripts/fuzz.sh --fuzz-only   # four hours per harness
#   bash scripts/fuzz.sh --fuzz-only abi scene   # only these harnesses
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${DC_FUZZ_BUILD_DIR:-$here/build-fuzz}"
seconds="${DC_FUZZ_SECONDS:-20}"
suite=1
if [[ "${1:-}" == "--fuzz-only" ]]; then suite=0; shift; fi
harnesses=("$@")
if [[ ${#harnesses[@]} -eq 0 ]]; then
  harnesses=(navdata at tracker_udp tracker_text framing_library roadmap_cache scenario scene abi)
fi

launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  export CCACHE_BASEDIR="$here" CCACHE_NOHASHDIR=1
fi
start=$(date +%s)
CC=clang CXX=clang++ cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDC_FUZZ=ON \
  -DDC_BUILD_BENCH=OFF -DDC_BUILD_CSHARP=OFF "${launcher[@]}" >/dev/null
if [[ $suite -eq 1 ]]; then
  cmake --build "$build" -j "$(nproc)"
else
  cmake --build "$build" -j "$(nproc)" --target $(printf 'fuzz_%s ' "${harnesses[@]}")
fi
echo "fuzz.sh: build $(( $(date +%s) - start )) s"

export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
if [[ $suite -eq 1 ]]; then
  t0=$(date +%s)
  # The install test builds a consumer against the sanitized library; it is covered by the
  # plain build, and its consumer is not built with the sanitizer runtime.
  ctest --test-dir "$build" --output-on-failure -j "$(nproc)" --timeout 900 -E '^install_package$'
  echo "fuzz.sh: sanitizer suite $(( $(date +%s) - t0 )) s"
fi

status=0
summary=""
for h in "${harnesses[@]}"; do
  work="$build/fuzz-corpus/$h"
  mkdir -p "$work"
  seeds=("$here/tests/fuzz/corpus/$h")
  [[ -d "$here/tests/fuzz/regress/$h" ]] && seeds+=("$here/tests/fuzz/regress/$h")
  dict=()
  [[ -f "$here/tests/fuzz/dict/$h.dict" ]] && dict=(-dict="$here/tests/fuzz/dict/$h.dict")
  log="$build/fuzz-$h.log"
  # -timeout: a slow input is a hang finding; -rss/-malloc_limit: runaway allocations are.
  if (cd "$build" && "./tests/fuzz/fuzz_$h" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2560 \
        -malloc_limit_mb=1024 -print_final_stats=1 -artifact_prefix="$build/fuzz-$h-" "${dict[@]}" \
        "$work" "${seeds[@]}" >"$log" 2>&1); then
    execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo '?')
    summary+="  $h: ok, $execs executions in ${seconds} s"$'\n'
  else
    status=1
    summary+="  $h: FINDING (see $log and $build/fuzz-$h-*)"$'\n'
    tail -40 "$log"
  fi
done
printf 'fuzz.sh: harnesses\n%s' "$summary"
echo "fuzz.sh: total $(( $(date +%s) - start )) s"
exit $status
