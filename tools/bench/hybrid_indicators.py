#!/usr/bin/env python3
"""Hybrid mode's indicators against the error they predict (issue 18, item 4): do the
pixels the cone pass marks as unsure (shading/hybrid_counters.h's UnsureBit, the EXR's
hybrid.unsure channel) hold the cone image's error?

Per scene (figure2 with its checks, figure2 with both board colours one plain grey as
shadows.py renders it, the SPD teapot as it is, six_spheres), at --res:
- a reference: ray mode at --ref-spp x --ref-shadow-rays (deterministic: ray mode's
  stratified spirals), cached by shadows.reference in out/bench/shadow_refs/;
- cone mode, hybrid mode at each --targets error (its EXR's hybrid.unsure holds the cone
  pass's marks; its unmarked pixels are cone mode's, which is checked), ray mode at --spps,
  each timed as the best of --repeat (shadows.timed_renders);
- per pixel, the cone image's squared error e (mean over R, G, B) against the reference;
  per indicator (and "any": the union, what the hybrid refines): the share of pixels it
  marks, the share of the cone's summed e in them (recall), the oracle's recall at the
  same share (the pixels of largest e), the oracle's share of pixels for the same recall,
  and the error it leaves in the pixels it does not mark as a relative RMSE
  (sqrt(sum e over them / P) / mean reference R, G, B): for "any", the floor under hybrid
  mode's error, which no --target-error lowers;
- hybrid mode's error and time beside the pure modes': the pure front's time at the
  hybrid's error (the fastest cone or ray row as good, or ray mode interpolated log-log
  between the bracketing rows, shadows.equal_error_of) and the hybrid's time over it:
  "on" the front within a tenth either way (the timing noise of a shared machine),
  "below" or "above" it; where every pure row has more error, "below" if one of them
  also took longer, else "past the rows".
Relative RMSE as shadows.py's: RMSE over R, G, B over the reference's mean R, G, B.
--plot draws, per scene, the share of the cone's squared error against the share of
pixels taken marked first (each indicator; in a random order within marked and
unmarked, so a straight line to the marked share's recall and on to 1) and taken by
the oracle (largest error first); and how the pixels' errors spread, marked against
unmarked (the share of pixels by per-pixel RMS error over the image's mean, beside the
middle target).

    .venv/bin/python tools/bench/hybrid_indicators.py [--res 128] [--scenes figure2,figure2_plain,teapot,six_spheres]
        [--ref-spp 4096] [--ref-shadow-rays 4] [--targets 0.02,0.01,0.005] [--spps 4,8,16,32,64,128,256]
        [--repeat 3] [--plot docs/hybrid/indicators.png] [--json FILE]

Needs numpy and the conetrace package (conetrace.read_image) in .venv/, and matplotlib for
--plot; run with python3, it runs itself again under .venv/bin/python.
"""
import argparse
import json
import os
import sys
import tempfile
from pathlib import Path

from benchlib import rerun_under_venv

try:
    import conetrace
    import numpy as np
except ImportError:
    rerun_under_venv()
    sys.exit("hybrid_indicators.py: needs numpy and the conetrace package (./tools/test installs them into .venv/)")

import shadows  # noqa: E402
from benchlib import ROOT, SHARED, Table, add_json_option, emit, load_average, machine  # noqa: E402

BOARD = ["-D", f"light_squares={shadows.PLAIN}", "-D", f"dark_squares={shadows.PLAIN}"]
# name -> (scene file, the arguments every render of it takes)
SCENES = {"figure2": (shadows.FIGURE2, []), "figure2_plain": (shadows.FIGURE2, BOARD),
          "teapot": (SHARED / "spd" / "teapot.nff", []), "six_spheres": (ROOT / "scenes" / "six_spheres.json", [])}
# kUnsureNames' order: bit k of hybrid.unsure.
INDICATORS = ["overflow", "edge", "penumbra", "texture", "secondary", "terminator", "highlight"]


def channels(path, names):
    """The named channels of an image as one (height, width, len(names)) float64 array."""
    have, pixels = conetrace.read_image(path)
    return np.stack([pixels[:, :, have.index(n)] for n in names], axis=2).astype(np.float64)


def rgb(path):
    return channels(path, ["R", "G", "B"])


def rel_rmse(image, ref):
    return float(np.sqrt(np.mean((image - ref) ** 2)) / np.mean(ref))


class Marks:
    """One scene's cone image against its reference: the per-pixel squared error and the
    cone pass's marks, flattened."""

    def __init__(self, cone, ref, unsure):
        self.e = np.mean((cone - ref) ** 2, axis=2).ravel()
        self.bits = unsure.ravel().astype(np.uint32)
        self.mean = float(np.mean(ref))
        self.total = float(self.e.sum())
        # The oracle's recall after n pixels, largest error first.
        self.oracle = np.concatenate([[0], np.cumsum(np.sort(self.e)[::-1])]) / max(self.total, 1e-300)

    def marked(self, indicator):
        """Which pixels an indicator (a name, or "any") marks, as a boolean array."""
        mask = (1 << len(INDICATORS)) - 1 if indicator == "any" else 1 << INDICATORS.index(indicator)
        return (self.bits & mask) != 0

    def oracle_recall(self, share):
        """The share of the summed error in the `share` of pixels of largest error."""
        return float(self.oracle[int(round(share * self.e.size))])

    def oracle_share(self, recall):
        """The share of pixels, largest error first, that holds `recall` of the summed error."""
        return float(np.searchsorted(self.oracle, recall * (1 - 1e-12)) / self.e.size)

    def row(self, indicator):
        """(share marked, recall, the oracle's recall at that share, the oracle's share at
        that recall, relative RMSE left unmarked)."""
        m = self.marked(indicator)
        share = float(m.mean())
        recall = float(self.e[m].sum() / self.total) if self.total > 0 else 0.0
        left = float(np.sqrt(self.e[~m].sum() / self.e.size) / self.mean)
        return share, recall, self.oracle_recall(share), self.oracle_share(recall), left


def scene_runs(a, name, d):
    """Renders one scene: its reference, cone, hybrid and ray modes. Returns (Marks, the
    rows of the front table as dicts, facts)."""
    path, extra = SCENES[name]
    res = f"{a.res}x{a.res}"
    ref_args = [*extra, "--mode", "ray", "--spp", a.ref_spp, "--shadow-rays", a.ref_shadow_rays]
    ref_path = shadows.reference(path, res, *ref_args)
    ref = rgb(ref_path)
    common = [*extra, "--res", res]
    configs = {"cone": common}
    configs.update({f"hybrid_{e}": [*common, "--mode", "hybrid", "--target-error", e] for e in a.targets})
    configs.update({f"ray_{spp}": [*common, "--mode", "ray", "--spp", spp] for spp in a.spps})
    best = shadows.timed_renders(a.repeat, path, Path(d) / name, configs)
    image = lambda key: Path(d) / name / f"{key}.exr"
    cone = rgb(image("cone"))
    unsure = channels(image(f"hybrid_{a.targets[0]}"), ["hybrid.unsure"])[:, :, 0]
    marks = Marks(cone, ref, unsure)
    # The cone pass does not depend on the target: every hybrid image carries the same
    # marks, and its unmarked pixels are cone mode's to the bit (test_render_hybrid.cpp).
    agree = True
    for e in a.targets:
        h = channels(image(f"hybrid_{e}"), ["R", "G", "B", "hybrid.unsure"])
        agree &= bool(np.array_equal(h[:, :, 3], unsure) and np.array_equal(h[:, :, :3][unsure == 0], cone[unsure == 0]))
    rows = [{"scene": name, "mode": "cone", "setting": None, "render s": best["cone"]["time"]["render_s"],
             "rays/px": 0.0, "rel RMSE": rel_rmse(cone, ref)}]
    for spp in a.spps:
        rows.append({"scene": name, "mode": "ray", "setting": spp, "spp": spp,
                     "render s": best[f"ray_{spp}"]["time"]["render_s"], "rays/px": float(spp),
                     "rel RMSE": rel_rmse(rgb(image(f"ray_{spp}")), ref)})
    for e in a.targets:
        s = best[f"hybrid_{e}"]
        h = s["hybrid"]
        rows.append({"scene": name, "mode": "hybrid", "setting": e, "render s": s["time"]["render_s"],
                     "rays/px": h["rays"] / marks.e.size, "rel RMSE": rel_rmse(rgb(image(f"hybrid_{e}")), ref),
                     "refined": h["refined"] / marks.e.size, "at cap": h["at_max_spp"] / marks.e.size})
    ref_s = json.loads(Path(str(ref_path) + ".stats.json").read_text())["time"]["render_s"]
    facts = {"reference": [str(v) for v in ref_args], "reference_s": ref_s, "reference_mean": marks.mean,
             "hybrid_unmarked_equal_cone": agree}
    if not agree:
        print(f"{name}: hybrid's unmarked pixels or marks differ from cone mode's", file=sys.stderr)
    return marks, rows, facts


def front(hybrid, pure):
    """The pure modes' time at the hybrid row's error: the fastest cone or ray row at most
    that error, or ray mode between the two rows bracketing it (log-log); None where every
    pure row's error is above it."""
    times = [r["render s"] for r in pure if r["rel RMSE"] <= hybrid["rel RMSE"]]
    between = shadows.equal_error_of(hybrid, [r for r in pure if r["mode"] == "ray"])
    if between["ray_s"] is not None:
        times.append(between["ray_s"])
    return min(times) if times else None


def verdict(hybrid, front_s, pure):
    # Within a tenth of the front is on it: best-of-N times on a shared machine vary so much.
    if front_s is not None:
        ratio = hybrid["render s"] / front_s
        return "on" if 0.9 <= ratio <= 1.1 else "below" if ratio < 1 else "above"
    # Every pure row has more error: below the front if one of them also took longer.
    return "below" if any(r["render s"] >= hybrid["render s"] for r in pure) else "past the rows"


def indicator_table(a, marks):
    t = Table("indicators", f"Cone pass's marks against cone mode's per-pixel squared error, at {a.res}x{a.res}, "
              f"reference ray mode at {a.ref_spp} spp x {a.ref_shadow_rays} shadow rays",
              [("scene", ""), ("indicator", ""), ("pixels marked", "{:.3f}"), ("error share (recall)", "{:.3f}"),
               ("oracle at same share", "{:.3f}"), ("oracle's pixels, same recall", "{:.4f}"),
               ("rel RMSE left unmarked", "{:.4f}")])
    for name, m in marks.items():
        for indicator in [*INDICATORS, "any"]:
            share, recall, oracle, pixels, left = m.row(indicator)
            if share > 0 or indicator == "any":
                t.add(name, indicator, share, recall, oracle, pixels, left)
    return t


def front_table(a, rows):
    t = Table("hybrid_front", f"Hybrid mode beside cone and ray mode, at {a.res}x{a.res}, same reference, "
              f"best of {a.repeat}; front s: the pure modes' time at the row's error",
              [("scene", ""), ("mode", ""), ("spp / target", ""), ("render s", "{:.3f}"), ("rays/px", "{:.1f}"),
               ("refined", "{:.3f}"), ("at cap", "{:.3f}"), ("rel RMSE", "{:.4f}"), ("floor", "{:.4f}"),
               ("front s", "{:.3f}"), ("time / front", "{:.2f}"), ("vs front", "")])
    for name, rs in rows.items():
        pure = [r for r in rs if r["mode"] != "hybrid"]
        for r in rs:
            if r["mode"] == "hybrid":
                f = front(r, pure)
                t.add(name, "hybrid", r["setting"], r["render s"], r["rays/px"], r["refined"], r["at cap"],
                      r["rel RMSE"], r["floor"], f, r["render s"] / f if f else None, verdict(r, f, pure))
            else:
                t.add(name, r["mode"], r["setting"], r["render s"], r["rays/px"], None, None, r["rel RMSE"], None,
                      None, None, "")
    return t


def plot(marks, target, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, grid = plt.subplots(2, len(marks), figsize=(3.2 * len(marks), 6.4), dpi=72, squeeze=False)
    colours = dict(zip(INDICATORS, plt.get_cmap("tab10").colors))
    for col, (name, m) in enumerate(marks.items()):
        ax = grid[0][col]
        # Log shares: the oracle gathers most of the error in a few percent of the pixels.
        x = np.logspace(np.log10(1 / m.e.size), 0, 300)
        ax.plot(x, [m.oracle_recall(v) for v in x], color="black", lw=1.5, label="oracle (true error)")
        for indicator in [*INDICATORS, "any"]:
            share, recall = m.row(indicator)[:2]
            if share == 0:
                continue
            # Marked pixels first, each group in a random order: the expected curve is
            # straight (on linear axes) to (share, recall), then on to (1, 1).
            y = np.where(x <= share, recall * x / share, recall + (1 - recall) * (x - share) / max(1 - share, 1e-12))
            style = dict(color="grey", lw=2.5, alpha=0.6) if indicator == "any" else dict(color=colours[indicator], lw=1)
            ax.plot(x, y, label=indicator, **style)
            ax.plot([share], [recall], marker="o", markersize=3, color=style["color"])
        ax.plot(x, x, color="black", lw=0.5, ls=":")
        ax.set_xscale("log")
        ax.set_title(name, fontsize=10)
        ax.set_xlabel("share of pixels, marked first", fontsize=8)
        ax.set_xlim(x[0], 1)
        ax.set_ylim(0, 1.01)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=6, loc="upper left")
        ax = grid[1][col]
        # Per-pixel RMS error over the image's mean, as pixel counts: where the unmarked
        # pixels lie against the marked ones. Error-free pixels are drawn at the floor.
        err = np.maximum(np.sqrt(m.e) / m.mean, 1e-5)
        bins = np.logspace(-5, np.log10(max(err.max(), 1e-4)) + 0.01, 40)
        any_mark, recall = m.marked("any"), m.row("any")[1]
        for which, label, colour, share in ((any_mark, "marked", "tab:red", recall),
                                            (~any_mark, "unmarked", "tab:blue", 1 - recall)):
            ax.hist(err[which], bins=bins, weights=np.full(which.sum(), 1 / m.e.size), histtype="step", color=colour,
                    lw=1.2, label=f"{label}: {which.mean():.0%} of pixels, {share:.1%} of error")
        # A pixel past this line alone holds more than its even share of an image whose
        # relative RMSE is the middle target.
        ax.axvline(target, color="black", lw=0.8, ls="--", label=f"target {target:g}")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("pixel's RMS error / image mean", fontsize=8)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=6, loc="upper left")
    grid[0][0].set_ylabel("share of the cone's squared error", fontsize=8)
    grid[1][0].set_ylabel("share of pixels per bin", fontsize=8)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp" + path.suffix)
    fig.savefig(tmp, pil_kwargs={"optimize": True})
    os.replace(tmp, path)
    print(f"wrote {path} ({path.stat().st_size // 1024} KB)", file=sys.stderr)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ints = lambda s: [int(v) for v in s.split(",") if v]
    p.add_argument("--res", type=int, default=128)
    p.add_argument("--scenes", type=lambda s: s.split(","), default=list(SCENES))
    p.add_argument("--ref-spp", type=int, default=4096)
    p.add_argument("--ref-shadow-rays", type=int, default=4)
    p.add_argument("--targets", type=lambda s: [float(v) for v in s.split(",") if v], default=[0.02, 0.01, 0.005],
                   help="hybrid mode's --target-error rows")
    p.add_argument("--spps", type=ints, default=[4, 8, 16, 32, 64, 128, 256], help="ray mode's rows")
    p.add_argument("--repeat", type=int, default=3, help="best of N for every timed render")
    p.add_argument("--plot", type=Path, metavar="PNG", help="also plot the curves (e.g. docs/hybrid/indicators.png)")
    add_json_option(p)
    a = p.parse_args()
    if a.plot:
        import matplotlib  # noqa: F401  (before any render: fail early)
    load_before = load_average()
    print(f"machine: {machine()}\nresolution {a.res}x{a.res}, threads all, best of {a.repeat}, "
          f"load {load_before}\n", flush=True)
    marks, rows, facts = {}, {}, {}
    with tempfile.TemporaryDirectory() as d:
        for name in a.scenes:
            (Path(d) / name).mkdir()
            marks[name], rows[name], facts[name] = scene_runs(a, name, d)
            for r in rows[name]:
                if r["mode"] == "hybrid":
                    r["floor"] = marks[name].row("any")[4]
    emit(a, [indicator_table(a, marks), front_table(a, rows)], scenes=facts, load_before=load_before,
         load_after=load_average(),
         settings={"res": a.res, "ref_spp": a.ref_spp, "ref_shadow_rays": a.ref_shadow_rays, "targets": a.targets,
                   "spps": a.spps, "repeat": a.repeat})
    print(f"load average after: {load_average()}")
    if a.plot:
        plot(marks, a.targets[len(a.targets) // 2], a.plot)


if __name__ == "__main__":
    main()
