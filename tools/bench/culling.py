#!/usr/bin/env python3
"""Culling alone on the SPD scenes: bench_culling (Google Benchmark, built with
-DCONETRACE_BENCHMARKS=ON) in its JSON format, as a table of nanoseconds and candidates
per primary cone of a 513x513 frame, for the cone BVH, single fat rays and fat rays in
packets of 8.

    python3 tools/bench/culling.py [--scenes balls,tetra] [--json FILE]

Each benchmark is one whole frame (a fixed iteration count), so it takes no --min-time.
"""
import argparse
import json
import subprocess

from benchlib import BUILD_BIN, SHARED, SPD_SCENES, Table, add_json_option, emit, machine

BENCH_CULLING = BUILD_BIN / "bench_culling"


def culling(scenes):
    """(ns per cone, candidates per cone) of each (scene stem, strategy)."""
    cmd = [str(BENCH_CULLING), "--benchmark_format=json", *map(str, scenes)]
    out = json.loads(subprocess.run(cmd, capture_output=True, text=True, check=True).stdout)
    runs = {}
    for b in out["benchmarks"]:
        scene, strategy = b["name"].split("/")[:2]
        runs[(scene, strategy)] = (b["ns/cone"] * 1e9, b["cand/cone"])  # the JSON holds seconds per cone
    return runs


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--scenes", default=",".join(SPD_SCENES))
    add_json_option(p)
    a = p.parse_args()
    print(f"machine: {machine()}\n")
    scenes = a.scenes.split(",")
    runs = culling([SHARED / "spd" / f"{s}.nff" for s in scenes])
    t = Table("culling", "Culling alone, every primary cone of a 513x513 frame once, one thread",
              [("scene", ""), ("embree-box ns/cone", "{:.0f}"), ("box cand/cone", "{:.2f}"),
               ("embree-fatray ns/cone", "{:.0f}"), ("fatray cand/cone", "{:.2f}"), ("box / fatray time", "{:.2f}"),
               ("fat rays in packets of 8, ns/cone", "{:.0f}"), ("single / packets", "{:.2f}")])
    for s in scenes:
        (box, box_cand), (fat, fat_cand) = runs[(s, "embree-box")], runs[(s, "embree-fatray")]
        packets = runs[(s, "embree-fatray-packets")][0]
        t.add(s, box, box_cand, fat, fat_cand, box / fat, packets, fat / packets)
    emit(a, [t], settings={"scenes": scenes})


if __name__ == "__main__":
    main()
