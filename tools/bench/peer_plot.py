#!/usr/bin/env python3
"""The plot of peer_equal_error.py: per scene, relative RMSE against render time, log-log,
for Mitsuba 3 and our ray mode at each spp (labelled) and cone mode as one point, with the
level of cone mode's error and where each sampling renderer reaches it. Drawn by
peer_equal_error.py --plot, or again from its --json file:

    .venv/bin/python tools/bench/peer_plot.py RESULTS.json OUT.png
"""
import json
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from benchlib import Table  # noqa: E402

STYLE = {"mitsuba": ("Mitsuba 3", "tab:orange", "o"), "ray": ("conetrace ray mode", "tab:blue", "s")}


def rows_of(t):
    return [dict(zip(t.names, r)) for r in t.rows]


def plot(curves, summary, path, subtitle=""):
    """Writes the figure to `path` (PNG or SVG by its suffix) from peer_equal_error.py's
    Tables peer_curves and peer_equal_error."""
    import matplotlib
    matplotlib.use("Agg")  # no display: a file only
    import matplotlib.pyplot as plt
    from matplotlib.ticker import NullFormatter

    points, summaries = rows_of(curves), {r["scene"]: r for r in rows_of(summary)}
    scenes = list(dict.fromkeys(r["scene"] for r in points))
    cols = min(3, len(scenes))
    nrows = math.ceil(len(scenes) / cols)
    fig, axes = plt.subplots(nrows, cols, figsize=(3.6 * cols, 3.0 * nrows), squeeze=False)
    for ax, name in zip(axes.flat, scenes):
        rs = [r for r in points if r["scene"] == name]
        cone = next(r for r in rs if r["mode"] == "cone")
        s = summaries.get(name, {})
        for key, series in (("mitsuba", [r for r in rs if r["renderer"] == "mitsuba"]),
                            ("ray", [r for r in rs if r["renderer"] == "conetrace" and r["mode"] == "ray"])):
            label, colour, marker = STYLE[key]
            series = sorted(series, key=lambda r: r["spp"])
            ax.plot([r["render s"] for r in series], [r["rel RMSE"] for r in series], marker=marker, ms=3.5,
                    lw=1.2, color=colour, label=label)
            for r in series:
                ax.annotate(str(r["spp"]), (r["render s"], r["rel RMSE"]), xytext=(3, 2),
                            textcoords="offset points", fontsize=6, color=colour)
            at = s.get("Mitsuba s" if key == "mitsuba" else "ray mode s")
            if at:
                ax.plot([at], [cone["rel RMSE"]], marker="|", ms=10, mew=1.5, color=colour)
        ax.axhline(cone["rel RMSE"], color="0.6", lw=0.8, ls=":")
        ax.plot([cone["render s"]], [cone["rel RMSE"]], marker="*", ms=11, color="tab:red", ls="none",
                label="conetrace cone mode")
        ax.set_xscale("log")
        ax.set_yscale("log")
        speedups = [f"{label} {s[col]:.1f}x" for label, col in (("Mitsuba", "speedup"), ("ray", "over ray mode"))
                    if s.get(col)]
        ax.set_title(name + (f"  (cone mode over {', '.join(speedups)})" if speedups else ""), fontsize=7.5)
        ax.set_xlabel("render s", fontsize=7)
        ax.set_ylabel("relative RMSE", fontsize=7)
        ax.tick_params(labelsize=6)
        ax.yaxis.set_minor_formatter(NullFormatter())  # 2x10^-1 and the like crowd the axis
        ax.grid(True, which="both", lw=0.3, alpha=0.5)
    for ax in list(axes.flat)[len(scenes):]:
        ax.axis("off")
    axes.flat[0].legend(fontsize=6, loc="upper right")
    fig.suptitle("Error against time, each renderer against its own converged render" +
                 (f" ({subtitle})" if subtitle else "") + "; | marks where it reaches cone mode's error, labels spp",
                 fontsize=8)
    fig.tight_layout()
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=90)
    plt.close(fig)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    doc = json.loads(Path(sys.argv[1]).read_text())
    tables = {t["key"]: Table.from_json(t) for t in doc["tables"]}
    s = doc.get("settings", {})
    plot(tables["peer_curves"], tables["peer_equal_error"], sys.argv[2],
         f"{s.get('res')}x{s.get('res')}, Mitsuba 3 {s.get('variant')}" if s else "")


if __name__ == "__main__":
    main()
