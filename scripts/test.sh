#!/usr/bin/env bash
# The README's test command: installs dependencies, builds, runs the whole test suite.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh"
cd "${CCERT_BUILD_DIR:-$root/build}"
# CCERT_CTEST_ARGS: extra ctest arguments (e.g. -LE golden), word-split on purpose.
# shellcheck disable=SC2086
ctest --output-on-failure -j"$(nproc)" ${CCERT_CTEST_ARGS:-}
