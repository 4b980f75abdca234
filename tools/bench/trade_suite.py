#!/usr/bin/env python3
"""The trade suite (issue 18 item 2, docs/trade.md), one command: cone mode over each trade
axis and ray mode at 1 to 1,024 spp on six_spheres, the SPD teapot and balls made diffuse,
figure2, figure3 and glass (plain grey boards), each against ray mode at 4,096 spp; then
error against time with the Pareto front, per scene, and the equal-error speedup table.

It runs the sweeps scenes/sweeps/trade.yaml and trade_boards.yaml at --res (copies of them
with the resolution, scenes and spps asked, in --work), resumably: a run again renders only
what is missing, references included (cached by their content-hash key). Then it writes,
into --out, for each error of --errors, trade_ERROR_RES.png (and .svg with --svg; a panel per scene),
and trade_speedup_RES.md (also printed).

    .venv/bin/python tools/bench/trade_suite.py [--res 64] [--scenes six_spheres,figure2] [--out docs/trade]
                                                [--work out/trade] [--jobs 1] [--ref-spp 4096] [--max-spp 1024]
                                                [--errors rel_rmse,rel_rmse_a,flip] [--full]

FLIP needs the flip-evaluator package (.venv/bin/pip install flip-evaluator); without it the
flip column is NULL and its plot is left out.
"""
import argparse
import os
import sys
from pathlib import Path

from benchlib import ROOT, rerun_under_venv

SPECS = [ROOT / "scenes" / "sweeps" / "trade.yaml", ROOT / "scenes" / "sweeps" / "trade_boards.yaml"]
FULL_RES = 512


def _scene_entries(spec):
    """The spec's scene entries, each made absolute (paths and generators' programs)."""
    folder = spec["__folder__"]
    out = []
    for entry in spec["scenes"] if isinstance(spec["scenes"], list) else [spec["scenes"]]:
        if isinstance(entry, dict):
            args = list(entry["generate"])
            args[0] = os.path.normpath(os.path.join(folder, args[0]))
            out.append(dict(entry, generate=args))
        else:
            out.append(os.path.normpath(os.path.join(folder, entry)))
    return out


def _entry_name(entry):
    from conetrace.sweep.trade import scene_name
    return scene_name(" ".join(map(str, entry["generate"])) if isinstance(entry, dict) else entry)


def derived_spec(source, a, work):
    """A copy of the spec `source` in `work` with the resolution, the scenes (by short name:
    six_spheres, diffuse_spd_teapot or teapot) and the spps of --res, --scenes, --ref-spp,
    --max-spp; None when none of its scenes is asked."""
    import yaml

    spec = yaml.safe_load(source.read_text())
    spec["__folder__"] = str(source.parent)
    entries = _scene_entries(spec)
    if a.scenes:
        entries = [e for e in entries if _entry_name(e) in a.scenes or _entry_name(e).split("_")[-1] in a.scenes]
    if not entries:
        return None
    del spec["__folder__"]
    spec["scenes"] = entries
    spec["options"]["res"] = f"{a.res}x{a.res}"
    spec["reference"]["spp"] = a.ref_spp
    for group in spec["axes"]:
        if group.get("mode") == ["ray"]:
            group["spp"] = {"from": 1, "to": a.max_spp, "factor": 2}
    out = work / f"{source.stem}_{a.res}.yaml"
    out.write_text(f"# Made by tools/bench/trade_suite.py from {source.relative_to(ROOT)}: do not edit.\n"
                   + yaml.safe_dump(spec, sort_keys=False, default_flow_style=None, width=120))
    return out


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    names = lambda s: [v for v in s.split(",") if v]
    p.add_argument("--res", type=int, default=64, help="WIDTH = HEIGHT of every render (default 64)")
    p.add_argument("--full", action="store_true", help=f"the full resolution, {FULL_RES}x{FULL_RES} (slow: "
                   "the references take minutes each)")
    p.add_argument("--scenes", type=names, help="only these scenes: six_spheres, teapot, balls, figure2, figure3, "
                   "glass (default: all)")
    p.add_argument("--ref-spp", type=int, default=4096, help="the reference's spp, ray mode (default 4096)")
    p.add_argument("--max-spp", type=int, default=1024, help="ray mode's rows: 1, 2, 4 ... to this (default 1024)")
    p.add_argument("--errors", type=names, default=["rel_rmse", "rel_rmse_a", "flip"],
                   help="a plot per error column (default rel_rmse,rel_rmse_a,flip); the table is by the first")
    p.add_argument("--out", type=Path, default=ROOT / "docs" / "trade", help="plots and table (default docs/trade)")
    p.add_argument("--work", type=Path, default=ROOT / "out" / "trade",
                   help="the derived specs, databases and reference cache (default out/trade)")
    p.add_argument("--jobs", type=int, default=1, help="local sweep workers (default 1: each job has every core, "
                   "so that timings are not shared)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--svg", action="store_true", help="each plot as SVG too (about 300 KB each: not committed)")
    a = p.parse_args()
    if a.full:
        a.res = FULL_RES
    if a.ref_spp <= a.max_spp:
        p.error(f"--ref-spp ({a.ref_spp}) must be above --max-spp ({a.max_spp}): ray mode at the reference's "
                "own spp would be the reference itself")
    rerun_under_venv()
    try:
        import pandas as pd
        from conetrace.sweep import driver
        from conetrace.sweep.database import Database
        from conetrace.sweep.local_backend import LocalBackend
        from conetrace.sweep.plot import plot_pareto
        from conetrace.sweep.table import flat_table
        from conetrace.sweep.trade import configurations, speedup_markdown
    except ImportError as e:
        sys.exit(f"trade_suite.py needs the conetrace package, pandas and matplotlib (./tools/test installs them "
                 f"in .venv/): {e}")
    a.work.mkdir(parents=True, exist_ok=True)
    a.out.mkdir(parents=True, exist_ok=True)
    specs = [s for s in (derived_spec(source, a, a.work) for source in SPECS) if s is not None]
    if not specs:
        p.error(f"no scene of {', '.join(a.scenes)} in {', '.join(s.name for s in SPECS)}")
    failed = 0
    frames = []
    for spec in specs:
        backend = LocalBackend(jobs=a.jobs)
        try:
            s = driver.run(str(spec), backend, show_progress=not a.no_progress)
        finally:
            backend.close()
        failed += s["failed"]
        print(f"{spec.name}: {s['done']} done, {s['failed']} failed of {s['jobs']} jobs", flush=True)
        _, jobs, db_path = driver.plan(str(spec))
        db = Database(db_path)
        try:
            frames.append(flat_table(db.rows([j.key for j in jobs])))
        finally:
            db.close()
    frame = pd.concat(frames, ignore_index=True)
    for error in a.errors:
        if error not in frame.columns or frame[error].isna().all():
            print(f"{error}: no values (flip needs .venv/bin/pip install flip-evaluator): no plot")
            continue
        for ext in ("png", "svg") if a.svg else ("png",):
            out = a.out / f"trade_{error}_{a.res}.{ext}"
            plot_pareto(configurations(frame, error=error), out, y_label=error,
                        title=f"{error} against render time, {a.res}x{a.res}, against ray mode at {a.ref_spp} spp")
            print(f"wrote {out}")
    table = speedup_markdown(configurations(frame, error=a.errors[0]), error=a.errors[0])
    out = a.out / f"trade_speedup_{a.res}.md"
    out.write_text(f"# Equal-error speedup at {a.res}x{a.res} (tools/bench/trade_suite.py --res {a.res})\n\n"
                   f"Each cone-mode configuration's time against ray mode's time at its {a.errors[0]} "
                   "(log-log between the bracketing spps); the reference is ray mode at "
                   f"{a.ref_spp} spp.\n\n{table}\n")
    print(table)
    print(f"wrote {out}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
