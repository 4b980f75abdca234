#!/usr/bin/env python3
"""A/B timing of two or more conetrace binaries on SPD scenes: each binary renders each
scene N times (--repeat, default 5), the binaries alternating run by run so that the
machine's noise falls on all of them alike; prints each one's best render time and its
speed-up over the first.

    python3 tools/bench/ab.py /tmp/old/conetrace,build/bin/conetrace balls,rings [-- --threads 1 ...]

Copy the old binary out of build/ first (cp build/bin/conetrace /tmp/old/). Extra
conetrace options follow "--" (default: --res 513x513 --threads 1).
"""
import argparse
import os
import sys

from benchlib import SHARED, best_of, render


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("binaries", help="comma-separated conetrace binaries; the first is the base")
    p.add_argument("scenes", help="comma-separated SPD scene names (../shared/spd/NAME.nff) or paths")
    p.add_argument("--repeat", type=int, default=5)
    argv = sys.argv[1:]
    cut = argv.index("--") if "--" in argv else len(argv)
    a = p.parse_args(argv[:cut])
    a.extra = argv[cut + 1:]
    bins = a.binaries.split(",")
    extra = a.extra or ["--res", "513x513", "--threads", "1"]
    for scene in a.scenes.split(","):
        path = scene if os.path.exists(scene) else SHARED / "spd" / f"{scene}.nff"
        best = best_of(a.repeat, {b: (lambda b=b: render(path, *extra, binary=b)) for b in bins})
        seconds = {b: best[b]["time"]["render_s"] for b in bins}
        base = seconds[bins[0]]
        print(scene, " ".join(f"{b}={seconds[b]:.3f} ({base / seconds[b]:.2f}x)" for b in bins), flush=True)


if __name__ == "__main__":
    main()
