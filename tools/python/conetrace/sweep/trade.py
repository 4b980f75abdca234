"""The speed/accuracy trade of a sweep's table (docs/sweeps.md, `plot --pareto` and
`speedup`; docs/trade.md): each configuration's time and error, the Pareto front of them,
and the equal-error speedup of cone mode over ray mode.

A configuration is a job's settings less the scene and repeat, its repeats averaged; its
name lists the settings away from their defaults ("coverage=approx", "mode=ray spp=64",
"default"). Ray mode's configurations that differ only in spp are its curve, against
which each cone-mode configuration's error is read off (log-log between the bracketing
spps, as tools/bench/shadows.py's equal_error_of does).
"""
import json
import math
import os

import conetrace

_DEFAULTS = {o["name"]: o["default"] for o in conetrace.OPTIONS if o["scope"] in ("render", "load")}
NOT_SETTINGS = ("scene", "repeat", "frame", "res", "threads")


def scene_name(label):
    """A scene's short name from the table's scene column: the file's name without its
    extension, a generated scene's program name and arguments (diffuse_spd_teapot)."""
    words = str(label).split()
    stem = os.path.splitext(os.path.basename(words[0]))[0] if words else str(label)
    return "_".join([stem] + [os.path.splitext(os.path.basename(w))[0] for w in words[1:]])


def config_name(params):
    """The settings of a job's params away from their defaults, as "name=value ..."; mode
    and spp first; "default" when there are none."""
    own = {k: v for k, v in params.items() if k not in NOT_SETTINGS and not k.startswith(("D.", "G."))
           and _DEFAULTS.get(k, object()) != v}
    first = [k for k in ("mode", "spp") if k in own]
    return " ".join(f"{k}={_text(own[k])}" for k in first + sorted(k for k in own if k not in first)) or "default"


def _text(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    return json.dumps(v) if isinstance(v, (list, dict)) else str(v)


def is_ray_mode(params):
    return params.get("mode") == "ray"


def configurations(frame, error="rel_rmse", time="render_s"):
    """{scene: [{"name", "ray", "spp", "time", "error", "rows"}]}: the done rows of the
    flat table `frame` (table.flat_table) by scene and configuration, time and error the
    means over its repeats; rows without the error (no reference) left out."""
    out = {}
    done = frame[frame["status"] == "done"]
    for label, g in done.groupby("scene", sort=False):
        scene = scene_name(label)
        by_name = {}
        rows = [(row, _params_of(row, frame.columns)) for _, row in g.iterrows()]
        # A setting every row of the scene shares (an option of the spec's, such as
        # max_rays) names no configuration.
        shared = {k: v for k, v in rows[0][1].items() if all(p.get(k, object()) == v for _, p in rows)}
        for row, params in rows:
            params = {k: v for k, v in params.items() if k not in shared}
            e, t = row.get(error), row.get(time)
            if e is None or t is None or (isinstance(e, float) and math.isnan(e)):
                continue
            c = by_name.setdefault(config_name(params), {"name": config_name(params), "ray": is_ray_mode(params),
                                                         "spp": params.get("spp", 1), "errors": [], "times": []})
            c["errors"].append(float(e))
            c["times"].append(float(t))
        out[scene] = [dict(name=c["name"], ray=c["ray"], spp=c["spp"], rows=len(c["times"]),
                           time=sum(c["times"]) / len(c["times"]), error=sum(c["errors"]) / len(c["errors"]))
                      for c in by_name.values()]
    return out


def _params_of(row, columns):
    """The spec's settings of a flat table's row: its parameter columns (those between the
    first columns and rel_rmse, table.flat_table's order), NaN ones left out."""
    names = list(columns)
    first, last = names.index("repeat") + 1, names.index("rel_rmse")
    params = {}
    for name in names[first:last]:
        v = row[name]
        if v is None or (isinstance(v, float) and math.isnan(v)):  # an axis of another group
            continue
        if hasattr(v, "item"):  # numpy scalars from pandas
            v = v.item()
        if isinstance(v, float) and v.is_integer() and isinstance(_DEFAULTS.get(name), int) and not isinstance(
                _DEFAULTS.get(name), bool):
            v = int(v)  # an int axis pandas widened to float beside the rows without it
        params[name] = v
    return params


def pareto_front(points):
    """The indices of the points (time, error) that no other point dominates (one at most
    as slow and at most as wrong, and better in one of them), ordered by time."""
    front = []
    for i, (t, e) in enumerate(points):
        dominated = any((t2 <= t and e2 <= e) and (t2 < t or e2 < e) for j, (t2, e2) in enumerate(points) if j != i)
        if not dominated:
            front.append(i)
    # Equal points: keep the first alone, so that the front is a staircase.
    seen, out = set(), []
    for i in sorted(front, key=lambda i: (points[i][0], points[i][1], i)):
        if tuple(points[i]) not in seen:
            seen.add(tuple(points[i]))
            out.append(i)
    return out


def loglog(x0, y0, x1, y1, y):
    """x where the line through (x0, y0) and (x1, y1) in log-log reaches y."""
    f = (math.log(y) - math.log(y0)) / (math.log(y1) - math.log(y0))
    return math.exp(math.log(x0) + f * (math.log(x1) - math.log(x0)))


def ray_time_at_error(rays, error):
    """Where ray mode's curve reaches `error`: {"spp", "time", "where"}, `rays` a list of
    {"spp", "time", "error"}. The spp is the first pair of consecutive spps whose errors
    bracket it (r0 above, r1 at or below), interpolated in log-log of (spp, error), and the
    time log-log in spp between theirs. Outside the curve, spp and time are None and
    "where" says which side: "below" (ray mode's error at its fewest spp is already at or
    below), "above" (its most spp do not reach it)."""
    ray = sorted(rays, key=lambda r: r["spp"])
    if not ray:
        return {"spp": None, "time": None, "where": "none"}
    if ray[0]["error"] <= error:
        return {"spp": None, "time": None, "where": "below"}
    for r0, r1 in zip(ray, ray[1:]):
        if r0["error"] > error >= r1["error"]:
            if r1["error"] <= 0:  # a log-log line cannot reach 0: take r1 itself
                return {"spp": r1["spp"], "time": r1["time"], "where": "at"}
            spp = loglog(r0["spp"], r0["error"], r1["spp"], r1["error"], error)
            f = math.log(spp / r0["spp"]) / math.log(r1["spp"] / r0["spp"])
            return {"spp": spp, "time": r0["time"] * (r1["time"] / r0["time"]) ** f, "where": "between"}
    return {"spp": None, "time": None, "where": "above"}


def speedups(configs):
    """For one scene's configurations (configurations()[scene]): a row per cone-mode
    configuration, fastest first: its name, time, error, ray mode's spp and time at that
    error, and the speedup (ray mode's time there over the configuration's). Outside ray
    mode's curve the speedup is a bound: "below" gives at most ray mode's time at its
    fewest spp over cone mode's (ray mode is at least as good there), "above" at least its
    time at its most spp."""
    rays = [c for c in configs if c["ray"]]
    rows = []
    for c in sorted((c for c in configs if not c["ray"]), key=lambda c: c["time"]):
        at = ray_time_at_error(rays, c["error"])
        row = dict(name=c["name"], time=c["time"], error=c["error"], ray_spp=at["spp"], ray_time=at["time"],
                   where=at["where"], speedup=None, bound=None)
        if at["time"] is not None:
            row["speedup"] = at["time"] / c["time"]
        elif at["where"] == "below":
            row["speedup"], row["bound"] = min(rays, key=lambda r: r["spp"])["time"] / c["time"], "at most"
        elif at["where"] == "above":
            row["speedup"], row["bound"] = max(rays, key=lambda r: r["spp"])["time"] / c["time"], "at least"
        rows.append(row)
    return rows


def speedup_markdown(by_scene, error="rel_rmse"):
    """The speedup table of every scene as markdown: a heading per scene, a row per cone
    configuration."""
    lines = []
    for scene, configs in by_scene.items():
        rows = speedups(configs)
        rays = sorted((c for c in configs if c["ray"]), key=lambda c: c["spp"])
        lines += [f"### {scene}", ""]
        if rays:
            lines.append("ray mode: " + ", ".join(f"{r['spp']} spp {r['error']:.4g} in {r['time']:.3g} s"
                                                  for r in rays))
        else:
            lines.append("ray mode: no rows (the speedups need ray mode's curve)")
        lines += ["", f"| cone mode | time s | {error} | ray spp at that error | ray time s | speedup |",
                  "|---|---|---|---|---|---|"]
        for r in rows:
            if r["ray_spp"] is not None:
                spp = f"{r['ray_spp']:.1f}"
            elif r["where"] == "below":
                spp = f"< {rays[0]['spp']}"
            elif r["where"] == "above":
                spp = f"> {rays[-1]['spp']}"
            else:
                spp = "-"
            ray_time = f"{r['ray_time']:.3g}" if r["ray_time"] is not None else "-"
            bound = {None: "", "at most": "≤ ", "at least": "≥ "}[r["bound"]]
            speedup = "-" if r["speedup"] is None else f"{bound}{r['speedup']:.2f}x"
            lines.append(f"| {r['name']} | {r['time']:.3g} | {r['error']:.4g} | {spp} | {ray_time} | {speedup} |")
        lines.append("")
    return "\n".join(lines)
