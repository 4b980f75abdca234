#!/usr/bin/env python3
"""The default scene (scenes/six_spheres.json) at 1024x1024: render time, cones per
second and peak memory on 1 and 2 threads, exact and approx coverage.

    python3 tools/bench/default_scene.py [--res 1024]
"""
import argparse

from benchlib import ROOT, machine, render, table


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--res", type=int, default=1024)
    p.add_argument("--repeat", type=int, default=3, help="best of N runs per setting")
    a = p.parse_args()
    print(f"machine: {machine()}\nresolution {a.res}x{a.res}, best of {a.repeat}\n")
    scene = ROOT / "scenes" / "six_spheres.json"
    rows = []
    for coverage in ("exact", "approx"):
        for accel in ("brute", "embree-fatray"):
            for threads in (1, 2):
                runs = [render(scene, "--res", f"{a.res}x{a.res}", "--threads", threads, "--coverage", coverage,
                               "--accel", accel) for _ in range(a.repeat)]
                s = min(runs, key=lambda r: r["time"]["render_s"])
                rows.append([coverage, accel, threads, f"{s['time']['render_s']:.3f}",
                             f"{s['throughput']['cones_per_s'] / 1e6:.2f}", f"{s['memory']['peak_rss_mib']:.0f}",
                             f"{s['time']['load_s'] + s['time']['build_s'] + s['time']['render_s'] + s['time']['write_s']:.3f}"])
    table(["coverage", "accel", "threads", "render s", "Mcones/s", "peak MiB", "total s (load+build+render+write)"], rows)


if __name__ == "__main__":
    main()
