#!/usr/bin/env python3
"""SPD scenes at 513x513: cone mode with each culling strategy beside Embree ray mode
(1 spp, centre rays) in the same run, and Havran's intersection tests per ray.

    python3 tools/bench/spd_table.py [--res 513] [--threads 2]
"""
import argparse
import re

from benchlib import SHARED, machine, per_cone, render, table

SCENES = ["balls", "gears", "mount", "rings", "teapot", "tetra", "tree"]


def havran_tests_per_ray(path):
    """The smallest N_IT (intersection tests per ray) published for each scene anywhere in
    one of Havran's files (the best grid, or the best octree, of all configurations)."""
    best, scene = {}, None
    for line in path.read_text().splitlines():
        word = line.strip()
        if word.lower() in SCENES:
            scene = word.lower()
        elif word.startswith("N_IT") and scene:
            values = [float(v) for v in word.split()[1:] if re.fullmatch(r"[0-9.]+", v)]
            if values:
                best[scene] = min(best.get(scene, float("inf")), *values)
    return best


def prims(stats):
    return stats["scene"]["spheres"] + stats["scene"]["polygons"]


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--res", type=int, default=513)
    p.add_argument("--threads", type=int, default=0)
    p.add_argument("--accels", default="embree-box,embree-fatray")
    p.add_argument("--repeat", type=int, default=5, help="best of N runs for the timed cone and ray runs")
    a = p.parse_args()
    grids = havran_tests_per_ray(SHARED / "spd" / "havran_stats_grids.txt")
    octrees = havran_tests_per_ray(SHARED / "spd" / "havran_stats_octrees.txt")
    print(f"machine: {machine()}\nresolution {a.res}x{a.res}, threads {a.threads or 'all'}, best of {a.repeat}\n")
    rows = []
    for scene in SCENES:
        path = SHARED / "spd" / f"{scene}.nff"
        # Best of N for ray mode and for each strategy, the runs taking turns (ray, then each
        # strategy, N rounds) so that the machine's noise falls on all of them alike.
        configs = {"ray": ["--mode", "ray", "--accel", "embree-box"]}
        configs.update({acc: ["--accel", acc] for acc in a.accels.split(",")})
        timed = {}
        for _ in range(a.repeat):
            for name, args in configs.items():
                r = render(path, "--res", f"{a.res}x{a.res}", "--threads", a.threads, *args)
                if name not in timed or r["time"]["render_s"] < timed[name]["time"]["render_s"]:
                    timed[name] = r
        ray = timed["ray"]
        # Tightness from a run that tests every candidate (occlusion culling would stop
        # counting hits behind the list's end): candidates over the primitives cones touch.
        # Every facet counts, also the back facets of cylinders that the default skips as
        # hidden (--no-surface-merge): what a cone touches does not depend on shading.
        touched = {acc: render(path, "--res", f"{a.res}x{a.res}", "--accel", acc, "--no-occlusion-cull",
                               "--no-surface-merge", "--no-shadows", "--threads", a.threads)
                   for acc in a.accels.split(",")}
        for accel in a.accels.split(","):
            s = timed[accel]
            t = s["time"]["render_s"]
            # Tightness of the culling stage (candidates: handed to the in/out test) and of
            # culling plus the in/out test (kept: handed to exact coverage).
            cand, hits = per_cone(touched[accel], "candidates"), per_cone(touched[accel], "hits")
            kept = per_cone(touched[accel], "coverage_evals")
            rows.append([scene, accel, f"{t:.3f}", f"{s['throughput']['cones_per_s'] / 1e6:.2f}",
                         f"{cand:.2f}", f"{per_cone(s, 'coverage_evals'):.2f}",
                         f"{hits:.2f}", f"{cand / max(hits, 1e-9):.2f}", f"{kept / max(hits, 1e-9):.2f}",
                         f"{ray['time']['render_s']:.3f}", f"{t / ray['time']['render_s']:.2f}",
                         grids.get(scene, "-"), octrees.get(scene, "-"), f"{s['accel']['build_s']:.3f}",
                         f"{s['accel']['memory_bytes'] / max(prims(s), 1):.0f}"])
    table(["scene", "accel", "cone s", "Mcones/s", "cand/cone", "cov/cone", "touched/cone",
           "cand/touched", "kept/touched", "ray s", "cone/ray", "best grid N_IT", "best octree N_IT",
           "build s", "accel B/prim"], rows)


if __name__ == "__main__":
    main()
