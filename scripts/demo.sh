#!/usr/bin/env bash
# The README's main-job command: installs dependencies, builds, and runs ccert on a
# bundled case.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh" --target ccert
"${CCERT_BUILD_DIR:-$root/build}/bin/ccert" lint "$root/cases/02_case_study_2_naive.yaml"
