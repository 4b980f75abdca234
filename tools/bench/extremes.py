#!/usr/bin/env python3
"""Stability at the extremes (issue 18, item 5), as curves: the coverage kernels' error
against the long-double oracle over spreads 1e-9 .. 1.4 rad and distances 1e-4 .. 1e7, per
primitive kind (sphere, plane, polygon), exact and approx; shadow cones' visibility across
a penumbra against the same oracle, by the light's spread and the world's scale; and how
often Embree's float triangles (--ray-precision float) pick the wrong one of two triangles
sharing an edge or let the ray through, by the ray's distance from the edge, at normal and
grazing incidence, over scene magnitudes 1e-4 .. 1e7 (exact never misses). The numbers
come from three tests of the extremes suite, which print them and assert their bounds
(tests/extremes: test_extremes, built with -DCONETRACE_TESTS=ON); this script reads those
lines, tabulates them, and plots them log-log (matplotlib; under python3 without it the
script runs again under .venv/bin/python, where tools/test installs it). 3-9 s.

    python3 tools/bench/extremes.py [--plot docs/extremes/extremes.png] [--json FILE]

An error of exactly 0 is drawn at 1e-17, below the plot's double-precision floor.
"""
import argparse
import os
import re
import subprocess
import sys
from collections import defaultdict
from pathlib import Path

from benchlib import BUILD_BIN, ROOT, Table, add_json_option, emit, rerun_under_venv

TEST_EXTREMES = BUILD_BIN / "test_extremes"
FILTER = ("CoverageCurves.ErrorAgainstTheOracleOverSpreadAndDistance:"
          "ShadowCones.VisibilityAgainstTheOracleOverSpreadAndScale:RayPrecision.*")
CURVE = re.compile(r"^extremes-curve (\w+) (exact|approx) (\S+) (\S+) (\S+)$")
RAYPREC = re.compile(r"^extremes-rayprec (\S+) (\S+) (\S+) (\S+) (\S+) (\S+)$")
SHADOW = re.compile(r"^extremes-shadow (\S+) (\S+) (\S+)$")
ZERO_FLOOR = 1e-17


def run_suite():
    proc = subprocess.run([str(TEST_EXTREMES), f"--gtest_filter={FILTER}"], capture_output=True, text=True)
    curves, shadow, rayprec = [], [], []
    for line in proc.stdout.splitlines():
        if m := CURVE.match(line):
            curves.append((m.group(1), m.group(2), *map(float, m.group(3, 4, 5))))
        elif m := SHADOW.match(line):
            shadow.append(tuple(map(float, m.groups())))
        elif m := RAYPREC.match(line):
            rayprec.append(tuple(map(float, m.groups())))
    if proc.returncode != 0 or not curves or not shadow or not rayprec:
        sys.exit(f"{TEST_EXTREMES} failed or printed no curves (exit {proc.returncode}):\n{proc.stdout[-3000:]}")
    return curves, shadow, rayprec


def worst_by(curves, axis):
    """{(kind, method): {value of the axis (2: spread, 3: distance): worst error}}."""
    out = defaultdict(dict)
    for c in curves:
        key, x = (c[0], c[1]), c[axis]
        out[key][x] = max(out[key].get(x, 0.0), c[4])
    return out


def tables(curves, shadow, rayprec):
    by_spread, by_distance = worst_by(curves, 2), worst_by(curves, 3)
    kinds = sorted({k for k, _ in by_spread})
    t1 = Table("extremes_spread", "Worst |kernel − oracle| over distances 1e-4 .. 1e7, by spread a",
               [("spread a", "{:g}")] + [(f"{k} {m}", "{:.1e}") for k in kinds for m in ("exact", "approx")])
    for a in sorted({c[2] for c in curves}):
        t1.add(a, *[by_spread[(k, m)][a] for k in kinds for m in ("exact", "approx")])
    t2 = Table("extremes_distance", "Worst |kernel − oracle| over spreads 1e-9 .. 1.4, by distance",
               [("distance", "{:g}")] + [(f"{k} {m}", "{:.1e}") for k in kinds for m in ("exact", "approx")])
    for d in sorted({c[3] for c in curves}):
        t2.add(d, *[by_distance[(k, m)][d] for k in kinds for m in ("exact", "approx")])
    # rayprec rows: (grazing, magnitude, delta, float wrong side, float miss, exact wrong side).
    grazings = sorted({r[0] for r in rayprec}, reverse=True)
    t3 = Table("extremes_rayprec", "Rays at two triangles sharing an edge: the share that float triangles send to "
               "the wrong one / let through, worst over magnitudes 1e-4 .. 1e7, by the target's distance from the "
               "edge over the triangles' size (exact, the double test: the wrong one)",
               [("distance from edge", "{:g}")] +
               [(f"float {what}, grazing {g:.3g}", "{:.3f}") for g in grazings for what in ("wrong", "miss")] +
               [("exact wrong, worst over angles", "{:.3f}")])
    for delta in sorted({r[2] for r in rayprec}):
        rs = [r for r in rayprec if r[2] == delta]
        cells = [max(r[i] for r in rs if r[0] == g) for g in grazings for i in (3, 4)]
        t3.add(delta, *cells, max(r[5] for r in rs))
    # shadow rows: (light spread, world scale, worst |visibility - oracle| across the penumbra).
    scales = sorted({r[1] for r in shadow})
    t4 = Table("extremes_shadow", "Shadow cones: worst |visibility − oracle| across a disk's penumbra, by the "
               "light's spread and the world's scale",
               [("light spread", "{:g}")] + [(f"scale {x:g}", "{:.1e}") for x in scales])
    for a in sorted({r[0] for r in shadow}):
        t4.add(a, *[next(r[2] for r in shadow if r[0] == a and r[1] == x) for x in scales])
    return [t1, t2, t4, t3]


def ensure_matplotlib():
    """Returns without matplotlib only by running this script again under .venv/bin/python,
    before any work is done."""
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        rerun_under_venv()
        sys.exit("extremes.py: --plot needs matplotlib (./tools/test installs it into .venv/)")


def plot(curves, shadow, rayprec, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, grid = plt.subplots(2, 2, figsize=(10, 7), dpi=60)
    axes = grid.flatten()
    styles = {"sphere": "o", "plane": "s", "polygon": "^"}
    for ax, axis, label in ((axes[0], 2, "spread a (rad)"), (axes[1], 3, "distance")):
        for (kind, method), pts in sorted(worst_by(curves, axis).items()):
            xs = sorted(pts)
            ax.plot(xs, [max(pts[x], ZERO_FLOOR) for x in xs], marker=styles.get(kind, "."), markersize=3,
                    linestyle="-" if method == "exact" else "--", label=f"{kind} {method}")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(label)
        ax.set_ylabel("worst |kernel − oracle|")
        ax.grid(True, which="major", alpha=0.3)
    axes[0].set_title("coverage over spread (worst over distances)", fontsize=9)
    axes[1].set_title("coverage over distance (worst over spreads)", fontsize=9)
    axes[0].legend(fontsize=7, ncol=2)
    ax = axes[2]
    for x in sorted({r[1] for r in shadow}):
        pts = sorted((r[0], r[2]) for r in shadow if r[1] == x)
        ax.plot([p[0] for p in pts], [max(p[1], ZERO_FLOOR) for p in pts], marker="o", markersize=3,
                label=f"scale {x:g}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("light's spread (rad)")
    ax.set_ylabel("worst |visibility − oracle|")
    ax.set_title("shadow cones across a penumbra", fontsize=9)
    ax.legend(fontsize=7)
    ax.grid(True, which="major", alpha=0.3)
    ax = axes[3]
    deltas = sorted({r[2] for r in rayprec if r[2] > 0})
    for g in sorted({r[0] for r in rayprec}, reverse=True):
        for i, what, style in ((3, "wrong", "-"), (4, "miss", "--")):
            worst = [max(r[i] for r in rayprec if r[0] == g and r[2] == d) for d in deltas]
            ax.plot(deltas, [max(w, 1e-3) for w in worst], marker="o", markersize=3, linestyle=style,
                    label=f"float {what}, grazing {g:.3g}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("target's distance from the edge / triangle size")
    ax.set_ylabel("share of rays (0 drawn at 1e-3)")
    ax.set_title("float triangles at a shared edge (worst over magnitudes)", fontsize=9)
    ax.legend(fontsize=6)
    ax.grid(True, which="major", alpha=0.3)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp" + path.suffix)
    fig.savefig(tmp, pil_kwargs={"optimize": True})
    os.replace(tmp, path)
    print(f"wrote {path} ({path.stat().st_size // 1024} KB)", file=sys.stderr)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--plot", type=Path, metavar="PNG", help="also plot the curves (e.g. docs/extremes/extremes.png)")
    add_json_option(p)
    a = p.parse_args()
    if a.plot:
        ensure_matplotlib()
    curves, shadow, rayprec = run_suite()
    emit(a, tables(curves, shadow, rayprec), settings={"test": f"test_extremes --gtest_filter={FILTER}"})
    if a.plot:
        plot(curves, shadow, rayprec, a.plot)


if __name__ == "__main__":
    main()
