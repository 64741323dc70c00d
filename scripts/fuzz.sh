#!/usr/bin/env bash
# The sanitizer and fuzzing part of CI (scripts/test.sh calls it). One clang build in
# build-fuzz/ (or $DC_FUZZ_BUILD_DIR) with AddressSanitizer + UndefinedBehaviorSanitizer and
# libFuzzer coverage, through ccache: the sanitizer suite (below) runs, then all nine harnesses
# of tests/fuzz, DC_FUZZ_JOBS at a time (default one per core), each for its CI seconds below
# (or DC_FUZZ_SECONDS) from its seeds and regression inputs.
# Any sanitizer report, broken invariant, slow input (> 10 s) or runaway allocation fails it.
#
# The sanitizer suite is a subset, to keep CI under its time on two cores: every module
# suite of the plugin (roadmap included), the director, the C ABI suite, the hardware and
# simulator suites, the host's bad-input table (host_bad_input) and every fuzz replay. Left out
# (they run in the plain build only): the rest of the host suite (whole scenario runs: ten
# minutes sanitized), stress_small and the stress replays (ten minutes and more sanitized),
# interop, the C# and package tests, samples_up_to_date. DC_SANITIZE_ALL=1 runs the whole
# suite sanitized (about 40 minutes on two loaded cores, 2026-12-19).
# Then a ThreadSanitizer build runs the director's asynchronous suites (ctest -L async).
#
#   bash scripts/fuzz.sh                         # CI: sanitizer suite + 20-40 s per harness
#   DC_FUZZ_SECONDS=14400 bash scripts/fuzz.sh --fuzz-only   # four hours per harness
#   bash scripts/fuzz.sh --fuzz-only abi scene   # only these harnesses
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${DC_FUZZ_BUILD_DIR:-$here/build-fuzz}"
# Seconds per harness in CI; DC_FUZZ_SECONDS sets every harness's time instead. scene and abi
# get 40: each input builds a context (5 and 40 inputs/s on the shared 2 cores, 2026-12-18).
declare -A ci_seconds=([navdata]=20 [at]=20 [tracker_udp]=20 [tracker_text]=20 [framing_library]=20
                       [roadmap_cache]=20 [scenario]=20 [scene]=40 [abi]=40)
harness_seconds() { echo "${DC_FUZZ_SECONDS:-${ci_seconds[$1]}}"; }
suite=1
if [[ "${1:-}" == "--fuzz-only" ]]; then suite=0; shift; fi
harnesses=("$@")
# Every harness's replay (seeds + regression inputs) is in the sanitizer suite.
all_harnesses=(navdata at tracker_udp tracker_text framing_library roadmap_cache scenario scene abi)
if [[ ${#harnesses[@]} -eq 0 ]]; then harnesses=("${all_harnesses[@]}"); fi

launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  export CCACHE_BASEDIR="$here" CCACHE_NOHASHDIR=1
fi
start=$(date +%s)
CC=clang CXX=clang++ cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDC_FUZZ=ON \
  -DDC_BUILD_BENCH=OFF -DDC_BUILD_CSHARP=OFF "${launcher[@]}" >/dev/null
suites=(api control coordinate director framing framing_library geometry hardware manipulate orientation plan roadmap safety scene sim toric trajectory)
if [[ "${DC_SANITIZE_ALL:-0}" == "1" ]]; then
  suite_targets=(all)
  suite_regex='.'
else
  suite_targets=($(printf 'test_%s ' "${suites[@]}") test_host dronecine-host $(printf 'replay_%s ' "${all_harnesses[@]}"))
  suite_regex="^($(IFS='|'; echo "${suites[*]}")|host_bad_input|fuzz_replay_.*)\$"
fi
if [[ $suite -eq 1 ]]; then
  cmake --build "$build" -j "$(nproc)" --target "${suite_targets[@]}" $(printf 'fuzz_%s ' "${harnesses[@]}")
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
  ctest --test-dir "$build" --output-on-failure -j "$(nproc)" --timeout 900 -R "$suite_regex" -E '^install_package$'
  echo "fuzz.sh: sanitizer suite $(( $(date +%s) - t0 )) s"
fi

# ThreadSanitizer on the director's worker threads (docs/director.md): its own build of the
# plugin and the C ABI suite (TSan excludes ASan), then the suites labelled async. About 40 s
# of tests and, with ccache warm, a minute of build on two cores. DC_TSAN_CI=0 skips it.
if [[ $suite -eq 1 && "${DC_TSAN_CI:-1}" != "0" ]]; then
  t0=$(date +%s)
  tsan="${DC_TSAN_BUILD_DIR:-$here/build-tsan}"
  cmake -S "$here" -B "$tsan" -G Ninja -DDC_TSAN=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDC_BUILD_BENCH=OFF \
    -DDC_BUILD_CSHARP=OFF "${launcher[@]}" >/dev/null
  cmake --build "$tsan" -j "$(nproc)" --target test_api
  TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1" ctest --test-dir "$tsan" -L async --output-on-failure --timeout 900
  echo "fuzz.sh: thread sanitizer $(( $(date +%s) - t0 )) s"
fi

# One harness: its log in fuzz-NAME.log, "ok EXECS" or "finding" in fuzz-NAME.result.
run_harness() {
  local h=$1 secs=$2
  local work="$build/fuzz-corpus/$h" log="$build/fuzz-$h.log"
  mkdir -p "$work"
  local seeds=("$here/tests/fuzz/corpus/$h")
  [[ -d "$here/tests/fuzz/regress/$h" ]] && seeds+=("$here/tests/fuzz/regress/$h")
  local dict=()
  [[ -f "$here/tests/fuzz/dict/$h.dict" ]] && dict=(-dict="$here/tests/fuzz/dict/$h.dict")
  # A harness's own LeakSanitizer suppressions (tests/fuzz/lsan/NAME.supp says why).
  local lsan=""
  [[ -f "$here/tests/fuzz/lsan/$h.supp" ]] && lsan="suppressions=$here/tests/fuzz/lsan/$h.supp"
  # -timeout: a slow input is a hang finding; -rss/-malloc_limit: runaway allocations are.
  if (cd "$build" && LSAN_OPTIONS="$lsan" "./tests/fuzz/fuzz_$h" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2560 \
        -malloc_limit_mb=1024 -print_final_stats=1 -artifact_prefix="$build/fuzz-$h-" "${dict[@]}" \
        "$work" "${seeds[@]}" >"$log" 2>&1); then
    echo "ok $(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo '?')" >"$build/fuzz-$h.result"
  else
    echo "finding" >"$build/fuzz-$h.result"
  fi
}

# Harnesses run DC_FUZZ_JOBS at a time (default: one per core); each is single-threaded.
jobs="${DC_FUZZ_JOBS:-$(nproc)}"
t0=$(date +%s)
for h in "${harnesses[@]}"; do
  while [[ $(jobs -rp | wc -l) -ge $jobs ]]; do wait -n || true; done
  rm -f "$build/fuzz-$h.result"
  run_harness "$h" "$(harness_seconds "$h")" &
done
wait
status=0
summary=""
for h in "${harnesses[@]}"; do
  read -r result execs <"$build/fuzz-$h.result" || result=finding
  if [[ "$result" == ok ]]; then
    summary+="  $h: ok, $execs executions in $(harness_seconds "$h") s"$'\n'
  else
    status=1
    summary+="  $h: FINDING (see $build/fuzz-$h.log and $build/fuzz-$h-*)"$'\n'
    tail -40 "$build/fuzz-$h.log"
  fi
done
echo "fuzz.sh: harnesses $(( $(date +%s) - t0 )) s"
printf 'fuzz.sh: harnesses\n%s' "$summary"
echo "fuzz.sh: total $(( $(date +%s) - start )) s"
exit $status
