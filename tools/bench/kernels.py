#!/usr/bin/env python3
"""Coverage kernel throughput, exact against approx: bench_coverage (Google Benchmark,
built with -DCONETRACE_BENCHMARKS=ON) in its JSON format, as one table of millions of
configurations per second (the median of --repetitions runs).

    python3 tools/bench/kernels.py [--min-time 0.5] [--repetitions 3] [--json FILE]
"""
import argparse
import json
import subprocess

from benchlib import BUILD_BIN, Table, add_json_option, emit, machine

BENCH_COVERAGE = BUILD_BIN / "bench_coverage"
SHAPES = {"Sphere": "sphere", "Plane": "plane", "Triangle": "triangle"}
# (label, in_or_out, mask, one_spread), in the table's order; approx has no one-spread runs.
CASES = [("partial", 0, 0, 0), ("in or out", 1, 0, 0), ("partial + mask", 0, 1, 0),
         ("partial, one spread", 0, 0, 1), ("partial + mask, one spread", 0, 1, 1)]


def medians(min_time, repetitions, only=None):
    """Items per second of each benchmark (its median), keyed by the run's name; `only`, a
    regular expression, runs just the benchmarks it matches (--benchmark_filter)."""
    cmd = [str(BENCH_COVERAGE), f"--benchmark_min_time={min_time}", f"--benchmark_repetitions={repetitions}",
           "--benchmark_report_aggregates_only=true", "--benchmark_format=json"]
    if only:
        cmd.append(f"--benchmark_filter={only}")
    out = json.loads(subprocess.run(cmd, capture_output=True, text=True, check=True).stdout)
    runs = {}
    for b in out["benchmarks"]:  # one repetition reports no aggregates
        if b.get("aggregate_name", "median") == "median":
            runs[b["run_name"]] = b["items_per_second"]
    return runs


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--min-time", type=float, default=0.5, help="Google Benchmark's --benchmark_min_time")
    p.add_argument("--repetitions", type=int, default=3)
    add_json_option(p)
    a = p.parse_args()
    print(f"machine: {machine()}\n")
    m = medians(a.min_time, a.repetitions)
    t = Table("kernels", f"Millions of configurations per second, median of {a.repetitions}",
              [("kernel", ""), ("exact M/s", "{:.3g}"), ("approx M/s", "{:.3g}"), ("approx / exact", "{:.2f}")])
    for bench, shape in SHAPES.items():
        for label, in_or_out, mask, one_spread in CASES:
            run = lambda approx: m.get(f"BM_{bench}/approx:{approx}/in_or_out:{in_or_out}/mask:{mask}/"
                                       f"one_spread:{one_spread}")
            exact, approx = run(0), run(1)
            if exact is None:
                continue
            t.add(f"{shape}, {label}", exact / 1e6, approx and approx / 1e6, approx and approx / exact)
    inout = Table("inout", "The quick in/out test alone, millions of tests per second, median of "
                  f"{a.repetitions}", [("shape", ""), ("partial set M/s", "{:.3g}"), ("in-or-out set M/s", "{:.3g}")])
    for bench, shape in SHAPES.items():
        inout.add(shape, m[f"BM_Inout{bench}/in_or_out:0"] / 1e6, m[f"BM_Inout{bench}/in_or_out:1"] / 1e6)
    emit(a, [t, inout], settings={"min_time": a.min_time, "repetitions": a.repetitions})


if __name__ == "__main__":
    main()
