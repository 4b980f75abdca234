#!/usr/bin/env bash
# Runs every benchmark behind BENCHMARKS.md into one log (build Release first: tools/demo or
# tools/test). Takes about 17 minutes on 2 cores (15 in a run of 2026-12-14 before scaling.py
# took the best of 3).
#   tools/bench/run_all.sh [LOG]
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
LOG="${1:-$ROOT/out/benchmarks.log}"
mkdir -p "$(dirname "$LOG")"
B="$ROOT/tools/bench"
{
  echo "# $(date -u +%FT%TZ) $(git -C "$ROOT" rev-parse --short HEAD)"
  echo "## coverage kernels"
  "$ROOT/build/bin/bench_coverage" --benchmark_min_time=0.5 --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
  echo "## default scene"; python3 "$B/default_scene.py"
  echo "## threads"; python3 "$B/threads.py"
  echo "## SPD"; python3 "$B/spd_table.py"
  echo "## culling alone"; "$ROOT/build/bin/bench_culling" --benchmark_min_time=0.5
  echo "## scaling"; python3 "$B/scaling.py"
  echo "## accuracy"; python3 "$B/accuracy.py"
  echo "## warnock"; python3 "$B/warnock_table.py"
  # SPD at 513x513 too: brute force per pixel makes it the longest part (~7 minutes).
  echo "## warnock SPD 513"; python3 "$B/warnock_table.py" --res 1024 --spd-res 513 --min-blocks 4
} 2>&1 | tee "$LOG"
