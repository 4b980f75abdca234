#!/usr/bin/env python3
"""Issue 17's overhead per job: small jobs (six_spheres at 64x64 by default) per second in
one Python process through the conetrace package, against the same jobs as CLI processes
(`conetrace render ... -o JOB.exr -q`, as a script would run them). Each way runs --jobs
jobs, best of --repeat rounds (the ways take turns); "overhead" is the wall time per job
less the render time the stats report (stats["time"]["render_s"]), and "x CLI" the jobs per
second over the CLI's.

    python3 tools/bench/python_overhead.py [--res 64] [--jobs 200] [--cli-jobs 40] [--repeat 3] [--json FILE]

Needs the package: run from the project's .venv/ (tools/test installs it), or with python3,
which then runs this script again under .venv/bin/python.
"""
import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from benchlib import rerun_under_venv

try:
    import conetrace
except ImportError:
    rerun_under_venv()
    sys.exit("python_overhead.py: the conetrace package is not installed (./tools/test installs it into .venv/)")

from benchlib import BIN, ROOT, Table, add_json_option, emit, machine  # noqa: E402

SCENE = ROOT / "scenes" / "six_spheres.json"


def cli_jobs(n, res, out_dir):
    """Wall seconds of n CLI processes, one after the other; their render seconds."""
    render_s = 0.0
    t0 = time.perf_counter()
    for i in range(n):
        stats = out_dir / f"cli{i}.json"
        subprocess.run([str(BIN), "render", str(SCENE), "--res", res, "-o", str(out_dir / f"cli{i}.exr"),
                        "--stats", str(stats), "-q"], check=True)
    wall = time.perf_counter() - t0
    # The stats files are read after the clock stops (reading them is no part of a job).
    for i in range(n):
        render_s += json.loads((out_dir / f"cli{i}.json").read_text())["time"]["render_s"]
    return wall, render_s


def python_jobs(n, res, out_dir, load_each, write):
    """Wall seconds of n jobs in this process; their render seconds."""
    render_s = 0.0
    scene = None if load_each else conetrace.load(SCENE)
    t0 = time.perf_counter()
    for i in range(n):
        s = conetrace.load(SCENE) if load_each else scene
        image = s.render(res=res)
        if write:
            image.write(out_dir / f"py{i}.exr")
        render_s += image.stats["time"]["render_s"]
    return time.perf_counter() - t0, render_s


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--res", type=int, default=64)
    p.add_argument("--jobs", type=int, default=200, help="jobs per round in Python")
    p.add_argument("--cli-jobs", type=int, default=40, help="jobs per round as CLI processes")
    p.add_argument("--repeat", type=int, default=3, help="best of N rounds per way")
    add_json_option(p)
    a = p.parse_args()
    res = f"{a.res}x{a.res}"
    print(f"machine: {machine()}\n{SCENE.name} at {res}, best of {a.repeat} rounds, default threads\n")
    ways = {
        "CLI process per job (-o EXR)": lambda d: cli_jobs(a.cli_jobs, res, d) + (a.cli_jobs,),
        "Python: render (scene loaded once)": lambda d: python_jobs(a.jobs, res, d, False, False) + (a.jobs,),
        "Python: load + render": lambda d: python_jobs(a.jobs, res, d, True, False) + (a.jobs,),
        "Python: render + write EXR": lambda d: python_jobs(a.jobs, res, d, False, True) + (a.jobs,),
    }
    best = {}
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(a.repeat):
            for name, run in ways.items():
                wall, render_s, n = run(Path(tmp))
                if name not in best or wall / n < best[name][0] / best[name][2]:
                    best[name] = (wall, render_s, n)
    cli_rate = best["CLI process per job (-o EXR)"][2] / best["CLI process per job (-o EXR)"][0]
    t = Table("python_overhead", f"{SCENE.name} at {res}: jobs per second, best of {a.repeat} rounds",
              [("way", ""), ("jobs", ""), ("jobs/s", "{:.1f}"), ("ms/job", "{:.2f}"), ("render ms/job", "{:.2f}"),
               ("overhead ms/job", "{:.2f}"), ("x CLI", "{:.1f}")])
    for name, (wall, render_s, n) in best.items():
        t.add(name, n, n / wall, 1e3 * wall / n, 1e3 * render_s / n, 1e3 * (wall - render_s) / n,
              (n / wall) / cli_rate)
    emit(a, [t], settings={"res": a.res, "jobs": a.jobs, "cli_jobs": a.cli_jobs, "repeat": a.repeat})


if __name__ == "__main__":
    main()
