#!/usr/bin/env python3
"""Writes an SPD scene of ../shared/spd/ made diffuse (every `f` line's Ks 0, background
black: shadows.diffuse_nff) to standard output: a sweep's generated scene (scenes/sweeps/
trade.yaml), so that cone mode and its ray-mode reference compute the same light paths as a
diffuse peer would.

    tools/bench/diffuse_spd.py teapot > teapot_diffuse.nff
"""
import sys
import tempfile
from pathlib import Path

from benchlib import SHARED, SPD_SCENES
from shadows import diffuse_nff


def main(argv):
    if len(argv) != 1 or argv[0] not in SPD_SCENES:
        sys.exit(f"usage: diffuse_spd.py NAME, NAME one of {', '.join(SPD_SCENES)} (../shared/spd/NAME.nff)")
    with tempfile.TemporaryDirectory() as d:
        sys.stdout.write(diffuse_nff(SHARED / "spd" / f"{argv[0]}.nff", d).read_text())


if __name__ == "__main__":
    main(sys.argv[1:])
