"""The gateway to matplotlib (Agg: no display): one column of a sweep's table against
another, a line per value of a third (--hue), repeats averaged, PNG or SVG."""
import re

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)


def plot_table(frame, x, y, out, hue=None, logx=False, logy=False, title=None):
    """Plots y against x from the DataFrame `frame` (done rows only), a line per hue
    value, the mean over rows sharing x (and hue); writes `out` (.png or .svg)."""
    frame = frame[frame["status"] == "done"]
    fig, ax = plt.subplots(figsize=(6.4, 4.2), dpi=100)
    groups = sorted(frame.groupby(hue), key=lambda kv: natural_key(kv[0])) if hue else [(None, frame)]
    ticks = set()
    for value, g in groups:
        if isinstance(value, tuple):  # pandas gives a 1-tuple when grouping by a list of one
            value = value[0]
        mean = g.groupby(x, sort=True)[y].mean()
        numeric = mean.index.dtype.kind in "iuf"
        xs = mean.index if numeric else [str(v) for v in mean.index]
        ax.plot(xs, mean.values, marker="o", label=f"{hue}={value}" if hue else None)
        if numeric:
            ticks.update(mean.index)
    if logx:
        ax.set_xscale("log")
    if logy:
        ax.set_yscale("log")
    if 0 < len(ticks) <= 12:  # a tick at each value swept (log axes alone mark only the decades)
        ax.set_xticks(sorted(ticks), [f"{t:g}" for t in sorted(ticks)])
        ax.minorticks_off()
    ax.set_xlabel(x)
    ax.set_ylabel(y)
    if title:
        ax.set_title(title)
    if hue:
        ax.legend(fontsize="small")
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)


def natural_key(value):
    """Sorts 64x64 before 128x128 and 2 before 10: numbers within text as numbers."""
    if isinstance(value, tuple):
        value = value[0]
    if isinstance(value, (int, float)):
        return (0, value)
    return (1, [(0, int(p)) if p.isdigit() else (1, p) for p in re.split(r"(\d+)", str(value))])
