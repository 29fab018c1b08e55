#!/usr/bin/env bash
# The README's main-job command: installs dependencies, builds, and runs `ccert check` on the
# paper's case study 2 (naive F_P with F_A: incompatible), writing every report format into
# build/report/ (CCERT_REPORT_DIR overrides). The finding is the expected outcome here, so
# `--fail-on none` keeps the exit code 0; in CI leave it out (docs/ci.md).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh" --target ccert
build="${CCERT_BUILD_DIR:-$root/build}"
report="${CCERT_REPORT_DIR:-$build/report}"
cd "$root"
"$build/bin/ccert" check cases/02_case_study_2_naive.yaml --report-dir "$report" --fail-on none
echo
echo "Reports in $report: open report.html in a browser (report.md, junit.xml, report.json,"
echo "and a witness_<joint>.csv per distinct witness beside it)."
