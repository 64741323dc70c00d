#!/usr/bin/env bash
# The README's test command: set up, build, run every test (GoogleTest and the C# smoke
# tests through ctest). Exit code is ctest's.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
bash "$here/scripts/build.sh" "$@"
cd "${DC_BUILD_DIR:-$here/build}"
ctest --output-on-failure -j "$(nproc)" --timeout 600
