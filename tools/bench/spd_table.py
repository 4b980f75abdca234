#!/usr/bin/env python3
"""SPD scenes at 513x513: cone mode with each culling strategy beside Embree ray mode
(1 spp, centre rays) in the same run, Havran's intersection tests per ray, and the primary
rays that hit against Havran's published count (UsedIntPrimRay).

    python3 tools/bench/spd_table.py [--res 513] [--threads 0] [--repeat 5] [--json FILE]
"""
import argparse
import re

from benchlib import SHARED, SPD_SCENES, Table, add_json_option, best_of, emit, machine, per_cone, render


def havran_tests_per_ray(path):
    """The smallest N_IT (intersection tests per ray) published for each scene anywhere in
    one of Havran's files (the best grid, or the best octree, of all configurations)."""
    best, scene = {}, None
    for line in path.read_text().splitlines():
        word = line.strip()
        if word.lower() in SPD_SCENES:
            scene = word.lower()
        elif word.startswith("N_IT") and scene:
            values = [float(v) for v in word.split()[1:] if re.fullmatch(r"[0-9.]+", v)]
            if values:
                best[scene] = min(best.get(scene, float("inf")), *values)
    return best


def havran_primary_hits(path):
    """UsedIntPrimRay of each scene: the primary rays hitting an object at 513x513, from the
    summary table whose header row names the scenes."""
    names = None
    for line in path.read_text().splitlines():
        words = line.split()
        if words and all(w in SPD_SCENES + ["lattice"] for w in words):
            names = words
        elif names and words and words[0].startswith("UsedIntPrimRay"):
            return dict(zip(names, map(int, words[1:])))
    return {}


def prims(stats):
    return stats["scene"]["spheres"] + stats["scene"]["polygons"]


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--res", type=int, default=513)
    p.add_argument("--threads", type=int, default=0)
    p.add_argument("--accels", default="embree-box,embree-fatray")
    p.add_argument("--repeat", type=int, default=5, help="best of N runs for the timed cone and ray runs")
    p.add_argument("--scenes", default=",".join(SPD_SCENES))
    add_json_option(p)
    a = p.parse_args()
    grids = havran_tests_per_ray(SHARED / "spd" / "havran_stats_grids.txt")
    octrees = havran_tests_per_ray(SHARED / "spd" / "havran_stats_octrees.txt")
    published = havran_primary_hits(SHARED / "spd" / "havran_stats_grids.txt")
    print(f"machine: {machine()}\nresolution {a.res}x{a.res}, threads {a.threads or 'all'}, best of {a.repeat}\n")
    accels = a.accels.split(",")
    t = Table("spd", f"SPD scenes at {a.res}x{a.res}, threads {a.threads or 'all'}, best of {a.repeat}",
              [("scene", ""), ("accel", ""), ("cone s", "{:.3f}"), ("Mcones/s", "{:.2f}"), ("cand/cone", "{:.2f}"),
               ("cov/cone", "{:.2f}"), ("touched/cone", "{:.2f}"), ("cand/touched", "{:.2f}"),
               ("kept/touched", "{:.2f}"), ("ray s", "{:.3f}"), ("cone/ray", "{:.2f}"), ("ray tests/ray", "{:.2f}"),
               ("best grid N_IT", ""),
               ("best octree N_IT", ""), ("build s", "{:.3f}"), ("accel B/prim", "{:.0f}")])
    havran = Table("havran", f"Primary rays that hit at {a.res}x{a.res} (ray mode, 1 spp) against UsedIntPrimRay",
                   [("scene", ""), ("hits", "{:,}"), ("published", "{:,}"), ("difference %", "{:+.4f}")])
    for scene in a.scenes.split(","):
        path = SHARED / "spd" / f"{scene}.nff"
        configs = {"ray": ["--mode", "ray", "--accel", "embree-box"]}
        # Both modes shade alike, with one hard shadow ray per hit and light: the issue's
        # measure is primary visibility (shadow cones have their own section, shadows.py).
        configs.update({acc: ["--accel", acc, "--driver", "pixel", "--shadow", "ray"] for acc in accels})
        timed = best_of(a.repeat, {name: (lambda args=args: render(path, "--res", f"{a.res}x{a.res}",
                                                                  "--threads", a.threads, *args))
                                   for name, args in configs.items()})
        ray = timed["ray"]
        # Ray mode's exact primitive tests (those Embree's traversal asks for) per ray,
        # primary and shadow, as Havran counts N_IT over all rays.
        rays = ray["counters"]["rays"]
        tests_per_ray = rays["tests"] / max(rays["primary"] + rays["shadow"], 1)
        # Tightness from a run that tests every candidate (occlusion culling would stop
        # counting hits behind the list's end): candidates over the primitives cones touch.
        # Every facet counts, also the back facets of cylinders that the default skips as
        # hidden (--no-surface-merge): what a cone touches does not depend on shading.
        touched = {acc: render(path, "--res", f"{a.res}x{a.res}", "--accel", acc, "--driver", "pixel", "--no-occlusion-cull",
                               "--no-surface-merge", "--no-shadows", "--threads", a.threads)
                   for acc in accels}
        for accel in accels:
            s = timed[accel]
            cone_s, ray_s = s["time"]["render_s"], ray["time"]["render_s"]
            # Tightness of the culling stage (candidates: handed to the in/out test) and of
            # culling plus the in/out test (kept: handed to exact coverage).
            cand, hits = per_cone(touched[accel], "candidates"), per_cone(touched[accel], "hits")
            kept = per_cone(touched[accel], "coverage_evals")
            t.add(scene, accel, cone_s, s["throughput"]["cones_per_s"] / 1e6, cand, per_cone(s, "coverage_evals"),
                  hits, cand / max(hits, 1e-9), kept / max(hits, 1e-9), ray_s, cone_s / ray_s, tests_per_ray,
                  grids.get(scene), octrees.get(scene), s["accel"]["build_s"],
                  s["accel"]["memory_bytes"] / max(prims(s), 1))
        if a.res == 513 and scene in published:
            hit = ray["counters"]["rays"]["hits"]
            havran.add(scene, hit, published[scene], 100 * (hit - published[scene]) / published[scene])
    emit(a, [t] + [havran] * bool(havran.rows), settings={"res": a.res, "threads": a.threads, "repeat": a.repeat})


if __name__ == "__main__":
    main()
