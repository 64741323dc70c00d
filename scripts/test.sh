#!/usr/bin/env bash
# The README's test command: set up, build, run every test (GoogleTest and the C# smoke
# tests through ctest), then the sanitizer build of the suite and every fuzz harness for a
# short time (scripts/fuzz.sh; DC_FUZZ_CI=0 skips it). Fails if any part fails.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
bash "$here/scripts/build.sh" "$@"
cd "${DC_BUILD_DIR:-$here/build}"
ctest --output-on-failure -j "$(nproc)" --timeout 600
if [[ "${DC_FUZZ_CI:-1}" != "0" ]]; then
  bash "$here/scripts/fuzz.sh"
fi
