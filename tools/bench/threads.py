#!/usr/bin/env python3
"""Thread scaling: render time on 1 thread over render time on 2 (or --threads N), for
the default scene and SPD scenes, cone mode and ray mode; best of --repeat runs each, the
1-thread and N-thread runs alternating.

    python3 tools/bench/threads.py [--res 1024] [--threads 2] [--repeat 5] [--json FILE]
"""
import argparse

from benchlib import ROOT, SHARED, Table, add_json_option, best_of, emit, machine, render


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--res", type=int, default=1024)
    p.add_argument("--threads", type=int, default=2)
    # Best of 5: any other process on the 2-core VM slows a 2-thread run (which needs both
    # cores) far more than a 1-thread one, so single runs understate the speed-up.
    p.add_argument("--repeat", type=int, default=5, help="best of N runs per setting")
    add_json_option(p)
    a = p.parse_args()
    print(f"machine: {machine()}\nresolution {a.res}x{a.res}, best of {a.repeat}, 1 and {a.threads} threads alternating\n")
    scenes = [ROOT / "scenes" / "six_spheres.json"] + [SHARED / "spd" / f"{s}.nff" for s in ("balls", "teapot", "tree")]
    t = Table("threads", f"{a.res}x{a.res}, best of {a.repeat}, 1 and {a.threads} threads alternating",
              [("scene", ""), ("mode", ""), ("1 thread s", "{:.3f}"), (f"{a.threads} threads s", "{:.3f}"),
               ("speed-up", "{:.2f}")])
    for scene in scenes:
        for mode in (["--accel", "embree-fatray", "--driver", "pixel"], ["--mode", "ray", "--accel", "embree-box"]):
            best = best_of(a.repeat, {n: (lambda n=n: render(scene, "--res", f"{a.res}x{a.res}", "--threads", n, *mode))
                                      for n in (1, a.threads)})
            one, many = best[1]["time"]["render_s"], best[a.threads]["time"]["render_s"]
            t.add(scene.stem, " ".join(mode), one, many, one / many)
    emit(a, [t], settings={"res": a.res, "threads": a.threads, "repeat": a.repeat})


if __name__ == "__main__":
    main()
