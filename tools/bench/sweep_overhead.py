#!/usr/bin/env python3
"""Issue 17's overhead per job through a sweep (docs/sweeps.md): small jobs (six_spheres at
64x64 by default, --jobs repeats of one setting, so each is its own job and row) run by
`conetrace.sweep` on the local backend with 1 and 2 worker processes and on a Dask
LocalCluster of 2, against the same jobs as CLI processes (python_overhead.py's). Each way
runs from an empty database, best of --repeat rounds (the ways take turns). "wall ms/job"
is the run's wall time (planning, starting the workers, every row written) per job;
"worker ms/job" a job's time in its worker (`job_s`: the render, the stats, the reply) less
its render time; "x CLI" the jobs per second over the CLI's. A LocalCluster's start (and
stop) is outside the wall time and shown apart.

    python3 tools/bench/sweep_overhead.py [--res 64] [--jobs 200] [--cli-jobs 40] [--repeat 3] [--json FILE]

Needs the package: run from the project's .venv/ (tools/test installs it), or with python3,
which then runs this script again under .venv/bin/python.
"""
import argparse
import os
import sqlite3
import sys
import tempfile
import time
from pathlib import Path

from benchlib import rerun_under_venv

try:
    import conetrace  # noqa: F401  (the package and what the sweeps need)
    from conetrace.sweep import driver
    from conetrace.sweep.local_backend import LocalBackend
except ImportError:
    rerun_under_venv()
    sys.exit("sweep_overhead.py: the conetrace package is not installed (./tools/test installs it into .venv/)")

from benchlib import ROOT, Table, add_json_option, emit, machine  # noqa: E402
from python_overhead import SCENE, cli_jobs  # noqa: E402


def sweep_jobs(n, res, folder, make_backend):
    """(wall seconds of the run, sum of render seconds, sum of worker seconds beyond the
    render, start seconds of the backend) for n jobs from an empty database."""
    spec = folder / "spec.yaml"
    spec.write_text(f"scenes: [{SCENE}]\noptions: {{res: {res}}}\nrepeats: {n}\n")
    db = folder / "spec.sqlite"
    for p in folder.glob("spec.sqlite*"):
        p.unlink()
    t0 = time.perf_counter()
    backend = make_backend()
    start_s = time.perf_counter() - t0
    try:
        with open(os.devnull, "w") as quiet:
            t0 = time.perf_counter()
            s = driver.run(str(spec), backend, show_progress=False, out=quiet)
            wall = time.perf_counter() - t0
    finally:
        backend.close()
    assert s["done"] == n, s
    with sqlite3.connect(db) as c:
        render_s, beyond_s = c.execute("SELECT SUM(render_s), SUM(job_s - render_s) FROM jobs").fetchone()
    return wall, render_s, beyond_s, start_s


def dask_backend(workers):
    from conetrace.sweep.dask_backend import DaskBackend
    return DaskBackend(workers=workers)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--res", type=int, default=64)
    p.add_argument("--jobs", type=int, default=200, help="jobs per round through a sweep")
    p.add_argument("--cli-jobs", type=int, default=40, help="jobs per round as CLI processes")
    p.add_argument("--repeat", type=int, default=3, help="best of N rounds per way")
    add_json_option(p)
    a = p.parse_args()
    res = f"{a.res}x{a.res}"
    print(f"machine: {machine()}\n{SCENE.name} at {res}, best of {a.repeat} rounds\n")
    ways = {
        "sweep, local, 1 worker": lambda: LocalBackend(jobs=1),
        "sweep, local, 2 workers": lambda: LocalBackend(jobs=2),
        "sweep, Dask LocalCluster, 2 workers": lambda: dask_backend(2),
    }
    best, cli = {}, None
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        for _ in range(a.repeat):
            wall, render_s = cli_jobs(a.cli_jobs, res, tmp)
            if cli is None or wall < cli[0]:
                cli = (wall, render_s)
            for name, make in ways.items():
                r = sweep_jobs(a.jobs, res, tmp, make)
                if name not in best or r[0] < best[name][0]:
                    best[name] = r
    cli_rate = a.cli_jobs / cli[0]
    t = Table("sweep_overhead", f"{SCENE.name} at {res}: jobs per second through a sweep, best of {a.repeat} rounds",
              [("way", ""), ("jobs", ""), ("jobs/s", "{:.1f}"), ("wall ms/job", "{:.2f}"),
               ("render ms/job", "{:.2f}"), ("worker ms/job", "{:.2f}"), ("start s", "{:.2f}"), ("x CLI", "{:.1f}")])
    t.add("CLI process per job (-o EXR)", a.cli_jobs, cli_rate, 1e3 * cli[0] / a.cli_jobs,
          1e3 * cli[1] / a.cli_jobs, None, None, 1.0)
    for name, (wall, render_s, beyond_s, start_s) in best.items():
        t.add(name, a.jobs, a.jobs / wall, 1e3 * wall / a.jobs, 1e3 * render_s / a.jobs, 1e3 * beyond_s / a.jobs,
              start_s if "Dask" in name else None, (a.jobs / wall) / cli_rate)
    emit(a, [t], settings={"res": a.res, "jobs": a.jobs, "cli_jobs": a.cli_jobs, "repeat": a.repeat})


if __name__ == "__main__":
    main()
