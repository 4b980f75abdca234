#!/usr/bin/env python3
"""The default scene (scenes/six_spheres.json) at 1024x1024: render time, cones per
second and peak memory on 1 and 2 threads, exact and approx coverage.

    python3 tools/bench/default_scene.py [--res 1024] [--repeat 3] [--json FILE]
"""
import argparse
import subprocess
import time

from benchlib import BIN, ROOT, Table, add_json_option, best_of, emit, machine, render


def startup_seconds(repeat=5):
    """Wall time of `conetrace --help`, best of `repeat`: the process's start-up alone."""
    best = float("inf")
    for _ in range(repeat):
        t0 = time.monotonic()
        subprocess.run([str(BIN), "--help"], capture_output=True, check=True)
        best = min(best, time.monotonic() - t0)
    return best


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--res", type=int, default=1024)
    p.add_argument("--repeat", type=int, default=3, help="best of N runs per setting")
    add_json_option(p)
    a = p.parse_args()
    print(f"machine: {machine()}\nresolution {a.res}x{a.res}, best of {a.repeat}\n")
    scene = ROOT / "scenes" / "six_spheres.json"
    t = Table("default_scene", f"six_spheres at {a.res}x{a.res}, best of {a.repeat}",
              [("coverage", ""), ("accel", ""), ("threads", ""), ("render s", "{:.3f}"), ("Mcones/s", "{:.2f}"),
               ("peak MiB", "{:.0f}"), ("total s (load+build+render+write)", "{:.3f}")])
    settings = [(coverage, accel, threads) for coverage in ("exact", "approx")
                for accel in ("brute", "embree-fatray") for threads in (1, 2)]
    best = best_of(a.repeat, {s: (lambda s=s: render(scene, "--res", f"{a.res}x{a.res}", "--threads", s[2],
                                                       "--coverage", s[0], "--accel", s[1], "--driver", "pixel")) for s in settings})
    for coverage, accel, threads in settings:
        s = best[(coverage, accel, threads)]
        tm = s["time"]
        t.add(coverage, accel, threads, tm["render_s"], s["throughput"]["cones_per_s"] / 1e6,
              s["memory"]["peak_rss_mib"], tm["load_s"] + tm["build_s"] + tm["render_s"] + tm["write_s"])
    startup = startup_seconds()
    print(f"conetrace --help: {startup:.3f} s (best of 5)\n")
    emit(a, [t], settings={"res": a.res, "repeat": a.repeat}, startup_s=startup)


if __name__ == "__main__":
    main()
