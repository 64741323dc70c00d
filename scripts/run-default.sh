#!/usr/bin/env bash
# The README's main command: set up, build, run the reference host on the default scenario.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
bash "$here/scripts/build.sh"
out="${DC_OUT_DIR:-$here/out/default}"
mkdir -p "$out"
"${DC_BUILD_DIR:-$here/build}/host/dronecine-host" run "$here/samples/scenarios/default.json" -o "$out"
