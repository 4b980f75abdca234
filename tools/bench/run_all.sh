#!/usr/bin/env bash
# Runs every benchmark and writes BENCHMARKS.md (tools/bench/report.py; its --help lists the
# options, which pass through). Build Release with tests and benchmarks first (tools/test).
# About 17 minutes on an idle 2-core machine; raw output goes to out/bench/.
#   tools/bench/run_all.sh [--out FILE] [--runs DIR] [--only STEP,...] [--from-runs]
set -euo pipefail
exec python3 "$(cd "$(dirname "$0")" && pwd)/report.py" "$@"
