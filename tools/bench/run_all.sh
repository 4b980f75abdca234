#!/usr/bin/env bash
# Runs every benchmark and writes BENCHMARKS.md (tools/bench/report.py; its --help lists the
# options, which pass through). Build Release with tests and benchmarks first (tools/test).
# About 65 minutes on this 2-core machine without the optional peer step (--skip peer; 2026-12-22,
# under the load of builds); raw output goes to out/bench/.
#   tools/bench/run_all.sh [--out FILE] [--runs DIR] [--only STEP,...] [--from-runs]
set -euo pipefail
exec python3 "$(cd "$(dirname "$0")" && pwd)/report.py" "$@"
