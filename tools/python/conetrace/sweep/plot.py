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


def plot_pareto(by_scene, out, x_label="render_s", y_label="rel_rmse", title=None):
    """Error against time, log-log, a panel per scene: cone mode's configurations as
    points, ray mode's spp as a line, the Pareto front (trade.pareto_front over both) as
    a staircase with its points ringed and named. `by_scene`: trade.configurations()."""
    from .trade import pareto_front

    scenes = list(by_scene)
    cols = min(3, max(1, len(scenes)))
    rows = (len(scenes) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(5.0 * cols, 4.0 * rows), dpi=100, squeeze=False)
    for ax in axes.flat[len(scenes):]:
        ax.set_visible(False)
    for ax, scene in zip(axes.flat, scenes):
        configs = [c for c in by_scene[scene] if c["time"] > 0 and c["error"] > 0]  # log axes
        cones = [c for c in configs if not c["ray"]]
        rays = sorted((c for c in configs if c["ray"]), key=lambda c: c["spp"])
        if rays:
            ax.plot([c["time"] for c in rays], [c["error"] for c in rays], marker="s", ms=4, color="tab:blue",
                    label="ray mode")
            for c in rays:
                ax.annotate(f"{c['spp']}", (c["time"], c["error"]), fontsize=6, color="tab:blue",
                            xytext=(3, 3), textcoords="offset points")
        if cones:
            ax.scatter([c["time"] for c in cones], [c["error"] for c in cones], s=14, color="tab:orange",
                       label="cone mode", zorder=3)
        front = [configs[i] for i in pareto_front([(c["time"], c["error"]) for c in configs])]
        if front:
            xs, ys = [], []
            for c in front:  # a staircase: what the fastest configuration at each time reaches
                if xs:
                    xs.append(c["time"])
                    ys.append(ys[-1])
                xs.append(c["time"])
                ys.append(c["error"])
            ax.plot(xs, ys, color="black", lw=0.8, alpha=0.7, label="Pareto front", zorder=2)
            ax.scatter([c["time"] for c in front], [c["error"] for c in front], s=60, facecolors="none",
                       edgecolors="black", zorder=4)
            for c in front:
                if not c["ray"]:
                    ax.annotate(c["name"], (c["time"], c["error"]), fontsize=6, xytext=(4, -8),
                                textcoords="offset points")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(scene, fontsize="medium")
        ax.set_xlabel(x_label)
        ax.set_ylabel(y_label)
        ax.grid(True, which="both", alpha=0.25)
        ax.legend(fontsize="x-small")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)
