#!/usr/bin/env python3
"""What `--coverage approx` (the paper's polynomials) gains in speed and pays in error
against `exact` (the closed forms), at two levels (issue 18, item 6):

- kernels, per primitive kind: approx's speed-up over exact in configurations per second
  (bench_coverage, the median of --repetitions), beside the largest |kernel - oracle| of
  each by spread band (test_coverage's tables, as coverage_accuracy.py reads them).
  bench_coverage draws every cone's spread log-uniform in [1e-4, 0.3] rad and has no
  argument that picks a band, so its speed-ups are over that mix: a row of their own per
  kind, beside the worst error of the bands the mix reaches (a < 0.5). test_coverage
  prints the largest error per band only, no mean.
- renders: six_spheres and figure2 (scenes/), the SPD teapot and balls, default options but
  --coverage: render time (best of --repeat, exact and approx taking turns), the approx
  image against the exact one (relative RMSE: the RMSE over R, G, B over the exact image's
  mean R, G, B; largest absolute difference over R, G, B; alpha alone), and coverage's
  share of primary visibility, estimated: the counters count coverage evaluations but do
  not time them, so the share is the primary cones' evaluations times the exact kernel's
  time per configuration (bench_coverage) over the render time of one thread with
  --no-shadows (best of --repeat too, taking turns with the others). Neither the kind of
  primitive evaluated nor whether its coverage was partial is counted (a cone wholly inside
  a primitive is evaluated too, and the kernel exits early), so the share is a range: "low"
  takes every evaluation as an early exit of the cheapest kernel the scene holds ("in or
  out"), "high" takes the evaluations of the pixels whose count AOVs show one evaluation,
  one hit and alpha 1 ("sure early exits") as early exits of the dearest kernel and every
  other as a partial one with a mask (partial + mask at one spread, the render's case).

    python3 tools/bench/approx_trade.py [--res 256] [--repeat 3] [--threads 0] [--min-time 0.5]
                                        [--repetitions 3] [--json FILE]
"""
import argparse
import json
import subprocess
import tempfile
from pathlib import Path

from benchlib import BIN, ROOT, SHARED, Table, add_json_option, best_of, emit, machine
from coverage_accuracy import error_bands
from kernels import medians
from shadows import render, rgb_mean

SCENES = {"six_spheres": ROOT / "scenes" / "six_spheres.json", "figure2": ROOT / "scenes" / "figure2.json",
          "teapot": SHARED / "spd" / "teapot.nff", "balls": SHARED / "spd" / "balls.nff"}
# test_coverage's shape names against bench_coverage's benchmarks (its polygons are triangles).
KINDS = {"sphere": "Sphere", "plane": "Plane", "polygon": "Triangle"}
BENCH_CASES = {"partial": (0, 0), "partial + mask": (0, 1), "in or out": (1, 0)}
MIX = "bench mix 1e-4 ≤ a ≤ 0.3"
MIX_BANDS = ("a < 1e-3", "1e-3 ≤ a < 0.1", "0.1 ≤ a < 0.5")  # the test's bands the mix reaches


def bench_name(kind, approx, in_or_out, mask, one_spread=0):
    return f"BM_{KINDS[kind]}/approx:{approx}/in_or_out:{in_or_out}/mask:{mask}/one_spread:{one_spread}"


def kernel_table(rates, bands, repetitions):
    t = Table("approx_kernels", "Kernels: largest |kernel − oracle| by spread band (test_coverage, 4000 random "
              "configurations per kind; no mean printed) and approx's speed-up over exact in configurations per "
              f"second (bench_coverage, median of {repetitions}; over its mix of spreads only)",
              [("kind", ""), ("spread a", ""), ("n", ""), ("exact worst", "{:.1e}"), ("approx worst", "{:.1e}")] +
              [(f"speed-up, {case}", "{:.2f}") for case in BENCH_CASES])
    for kind in KINDS:
        rs = [b for b in bands if b[0] == kind]
        for _, band, n, exact, approx in rs:
            t.add(kind, band, n, exact, approx, *[None] * len(BENCH_CASES))
        reached = [b for b in rs if b[1] in MIX_BANDS]
        speedups = [rates[bench_name(kind, 1, *c)] / rates[bench_name(kind, 0, *c)] for c in BENCH_CASES.values()]
        t.add(kind, MIX, None, max(b[3] for b in reached), max(b[4] for b in reached), *speedups)
    return t


def compare(image, ref, channels, d):
    """`conetrace compare --json` of two images over `channels`: {channel: metrics}."""
    j = Path(d) / "cmp.json"
    subprocess.run([str(BIN), "compare", str(image), str(ref), "--channels", channels, "--json", str(j)], check=True,
                   capture_output=True, text=True)
    return json.loads(j.read_text())


def image_errors(image, ref, d):
    """(relative RMSE over R, G, B, largest |difference| over R, G, B, alpha RMSE, alpha's
    largest |difference|) of `image` against `ref`."""
    rgb, alpha = compare(image, ref, "RGB", d), compare(image, ref, "A", d)["A"]
    rmse = (sum(v["rmse"] ** 2 for v in rgb.values()) / len(rgb)) ** 0.5
    return rmse / rgb_mean(ref), max(v["max_abs"] for v in rgb.values()), alpha["rmse"], alpha["max_abs"]


def sure_early_exits(image, d):
    """The pixels of a cone-mode EXR whose primary cone made one coverage evaluation, had
    one hit and alpha 1: a cone wholly inside one primitive, whose kernel exits early. The
    count AOVs through `oiiotool --dumpdata` (no Python image library needed)."""
    counts = Path(d) / "counts.exr"
    subprocess.run(["oiiotool", str(image), "--ch", "A,count.coverage_evals,count.hits", "-o", str(counts)],
                   check=True, capture_output=True)
    out = subprocess.run(["oiiotool", "--dumpdata", str(counts)], check=True, capture_output=True, text=True).stdout
    n = 0
    for line in out.splitlines():
        if line.lstrip().startswith("Pixel ("):
            alpha, evals, hits = map(float, line.split(":", 1)[1].split())
            # Full coverage (kFullCoverage: within 1e-9 of 1) is 1 in the EXR's 32-bit floats.
            n += evals == 1 and hits == 1 and alpha == 1
    return n


def kinds_in(stats):
    """The primitive kinds of a scene, by test_coverage's names."""
    s = stats["scene"]
    return [k for k, n in (("sphere", s.get("spheres", 0)), ("plane", s.get("planes", 0)),
                           ("polygon", s.get("polygons", 0))) if n]


def render_table(a, rates, d):
    t = Table("approx_renders", f"Renders at {a.res}x{a.res}, threads {a.threads or 'all'}, best of {a.repeat}: approx "
              "against exact", [("scene", ""), ("exact s", "{:.3f}"), ("approx s", "{:.3f}"),
                                ("speed-up", "{:.2f}"), ("RGB rel RMSE", "{:.1e}"), ("RGB max abs", "{:.1e}"),
                                ("alpha RMSE", "{:.1e}"), ("alpha max abs", "{:.1e}"), ("cov/cone", "{:.2f}"),
                                ("1-thread s, no shadows", "{:.3f}"), ("sure early exits", "{:.0%}"),
                                ("coverage share, low", "{:.0%}"), ("coverage share, high", "{:.0%}")])
    # Seconds per evaluation of the exact kernel: an early exit, and a render's partial case.
    early_s = {k: 1 / rates[bench_name(k, 0, 1, 0)] for k in KINDS}
    partial_s = {k: 1 / rates[bench_name(k, 0, 0, 1, 1)] for k in KINDS}
    for scene, path in SCENES.items():
        res = ["--res", f"{a.res}x{a.res}"]
        configs = {"exact": ["--threads", a.threads, "--coverage", "exact"],
                   "approx": ["--threads", a.threads, "--coverage", "approx"],
                   # Primary visibility alone (and shading), exact, for coverage's share.
                   "alone": ["--threads", 1, "--no-shadows"]}
        best = best_of(a.repeat, {name: (lambda name=name, args=args: render(path, Path(d) / f"{scene}_{name}.exr",
                                                                             *res, *args))
                                  for name, args in configs.items()})
        # The best runs' images are overwritten by later ones; every run's image is the same.
        errors = image_errors(Path(d) / f"{scene}_approx.exr", Path(d) / f"{scene}_exact.exr", d)
        alone = best["alone"]
        evals = alone["counters"]["by_kind"]["primary"]["coverage_evals"]
        early = sure_early_exits(Path(d) / f"{scene}_alone.exr", d)
        kinds, alone_s = kinds_in(alone), alone["time"]["render_s"]
        low = evals * min(early_s[k] for k in kinds)
        high = early * max(early_s[k] for k in kinds) + (evals - early) * max(partial_s[k] for k in kinds)
        exact_s, approx_s = best["exact"]["time"]["render_s"], best["approx"]["time"]["render_s"]
        t.add(scene, exact_s, approx_s, exact_s / approx_s, *errors,
              best["exact"]["counters"]["per_primary_cone"]["coverage_evals"], alone_s, early / max(evals, 1),
              low / alone_s, high / alone_s)
    return t


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--res", type=int, default=256)
    p.add_argument("--repeat", type=int, default=3, help="best of N renders of each method")
    p.add_argument("--threads", type=int, default=0)
    p.add_argument("--min-time", type=float, default=0.5, help="Google Benchmark's --benchmark_min_time")
    p.add_argument("--repetitions", type=int, default=3)
    add_json_option(p)
    a = p.parse_args()
    print(f"machine: {machine()}\n")
    rates = medians(a.min_time, a.repetitions, only=f"BM_({'|'.join(KINDS.values())})/")
    kernels = kernel_table(rates, error_bands(), a.repetitions)
    with tempfile.TemporaryDirectory() as d:
        renders = render_table(a, rates, d)
    emit(a, [kernels, renders], settings={"res": a.res, "repeat": a.repeat, "threads": a.threads,
                                          "min_time": a.min_time, "repetitions": a.repetitions})


if __name__ == "__main__":
    main()
