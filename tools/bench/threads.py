#!/usr/bin/env python3
"""Thread scaling: render time on 1 thread over render time on 2 (or --threads N), for
the default scene and SPD scenes, cone mode and ray mode; best of --repeat runs each, the
1-thread and N-thread runs alternating.

    python3 tools/bench/threads.py [--res 1024] [--threads 2]
"""
import argparse

from benchlib import ROOT, SHARED, machine, render, table


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--res", type=int, default=1024)
    p.add_argument("--threads", type=int, default=2)
    # Best of 5: any other process on the 2-core VM slows a 2-thread run (which needs both
    # cores) far more than a 1-thread one, so single runs understate the speed-up.
    p.add_argument("--repeat", type=int, default=5, help="best of N runs per setting")
    a = p.parse_args()
    print(f"machine: {machine()}\nresolution {a.res}x{a.res}, best of {a.repeat}, 1 and {a.threads} threads alternating\n")
    scenes = [ROOT / "scenes" / "six_spheres.json"] + [SHARED / "spd" / f"{s}.nff" for s in ("balls", "teapot", "tree")]
    rows = []
    for scene in scenes:
        for mode in (["--accel", "embree-fatray"], ["--mode", "ray", "--accel", "embree-box"]):
            # 1 and N threads alternate run by run, so that a busy moment of the shared
            # machine falls on both sides rather than on all of one side's runs.
            t = {1: float("inf"), a.threads: float("inf")}
            for _ in range(a.repeat):
                for n in (1, a.threads):
                    s = render(scene, "--res", f"{a.res}x{a.res}", "--threads", n, *mode)
                    t[n] = min(t[n], s["time"]["render_s"])
            rows.append([scene.stem, " ".join(mode), f"{t[1]:.3f}", f"{t[a.threads]:.3f}", f"{t[1] / t[a.threads]:.2f}"])
    table(["scene", "mode", "1 thread s", f"{a.threads} threads s", "speed-up"], rows)


if __name__ == "__main__":
    main()
