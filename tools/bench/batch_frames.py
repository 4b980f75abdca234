#!/usr/bin/env python3
"""Issue 17's batch rendering: frames per second for a camera path around six_spheres
(a --frames orbit at --res, EXR out), and the write's share of a frame.

Ways, each from an empty output folder (and database), best of --repeat rounds:
- "one process, serial": set the camera, render, write, one frame after the other, OpenEXR
  with no threads of its own (the writing thread compresses alone) and with one per core;
- "one process, batch": conetrace.batch.render_frames (the accelerator built once, each
  image written on a writer thread while the next frame renders, OpenEXR's threads);
- a sweep with the same orbit as its `frames` (docs/sweeps.md): the local backend with 1
  and 2 worker processes, and a Dask LocalCluster of 2 (its start outside the time).
"frames/s" is frames over the wall time (a sweep's: planning, the workers' start, every row
written); "render ms" and "write ms" a frame's mean render and write (the write on the
writer thread in a batch); "write share" the part of a frame's wall time the write adds to
its render: 1 - render / (wall per frame), in one process (a sweep's wall time holds its
workers' start too, and with two workers the frames overlap each other).

    python3 tools/bench/batch_frames.py [--res 512] [--frames 64] [--repeat 2] [--json FILE]

Needs the package: run from the project's .venv/ (tools/test installs it), or with python3,
which then runs this script again under .venv/bin/python.
"""
import argparse
import json
import os
import shutil
import sqlite3
import sys
import tempfile
import time
from pathlib import Path

from benchlib import rerun_under_venv

try:
    import conetrace
    from conetrace import _conetrace, batch
    from conetrace.sweep import driver
    from conetrace.sweep.local_backend import LocalBackend
except ImportError:
    rerun_under_venv()
    sys.exit("batch_frames.py: the conetrace package is not installed (./tools/test installs it into .venv/)")

from benchlib import ROOT, Table, add_json_option, emit, machine  # noqa: E402

SCENE = ROOT / "scenes" / "six_spheres.json"
# six_spheres' own camera is on this circle: frame 0 is the scene's view.
ORBIT = {"center": [0.0, 0.0, 0.9], "radius": 11.0, "height": 1.7}
CORES = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1


def fresh(folder):
    if folder.exists():
        shutil.rmtree(folder)
    folder.mkdir(parents=True)
    return folder


def serial(cameras, res, out, exr_threads):
    """(wall s, render s, write s) of the frames rendered and written one after the other."""
    _conetrace.set_exr_threads(exr_threads)
    scene = conetrace.load(SCENE)
    render_s = write_s = 0.0
    t0 = time.perf_counter()
    for i, cam in enumerate(cameras):
        scene.set_camera(**cam)
        t = time.perf_counter()
        image = scene.render(res=res)
        t1 = time.perf_counter()
        image.write(out / f"f{i:04d}.exr")
        render_s += t1 - t
        write_s += time.perf_counter() - t1
    return time.perf_counter() - t0, render_s, write_s


def in_batch(cameras, res, out):
    _conetrace.set_exr_threads(CORES)
    done = batch.render_frames(conetrace.load(SCENE), cameras, str(out / "f{frame:04d}.exr"), res=res)
    return done.wall_s, sum(f.render_s for f in done.frames), sum(f.write_s for f in done.frames)


def in_sweep(n, res, folder, make_backend):
    """(wall s, render s, write s, backend start s) of the orbit as a sweep's frames."""
    spec = folder / "spec.yaml"
    spec.write_text(json.dumps({"scenes": [str(SCENE)], "options": {"res": res},
                                "frames": {"orbit": ORBIT, "count": n}, "images": "out/f{frame:04d}.exr"}))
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
    with sqlite3.connect(folder / "spec.sqlite") as c:
        render_s, write_s = c.execute("SELECT SUM(render_s), SUM(json_extract(stats, '$.time.write_s')) "
                                      "FROM jobs").fetchone()
    return wall, render_s, write_s, start_s


def dask_backend(workers):
    from conetrace.sweep.dask_backend import DaskBackend
    return DaskBackend(workers=workers)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--res", type=int, default=512)
    p.add_argument("--frames", type=int, default=64)
    p.add_argument("--repeat", type=int, default=2, help="best of N rounds per way")
    add_json_option(p)
    a = p.parse_args()
    res = f"{a.res}x{a.res}"
    n = a.frames
    cameras = batch.orbit(count=n, **ORBIT)
    print(f"machine: {machine()}\n{SCENE.name} at {res}, a {n}-frame orbit, EXR out, best of {a.repeat} rounds\n")
    # (1: one process, where the write's share of the wall time is measured; 0: a sweep)
    ways = {
        "one process, serial, OpenEXR without threads": (1, lambda d: serial(cameras, res, fresh(d), 0)),
        f"one process, serial, OpenEXR {CORES} threads": (1, lambda d: serial(cameras, res, fresh(d), CORES)),
        "one process, batch (writer thread)": (1, lambda d: in_batch(cameras, res, fresh(d))),
        "sweep frames, local, 1 worker": (0, lambda d: in_sweep(n, res, fresh(d), lambda: LocalBackend(jobs=1))),
        "sweep frames, local, 2 workers": (0, lambda d: in_sweep(n, res, fresh(d), lambda: LocalBackend(jobs=2))),
        "sweep frames, Dask LocalCluster, 2 workers": (0, lambda d: in_sweep(n, res, fresh(d),
                                                                             lambda: dask_backend(2))),
    }
    best = {}
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(a.repeat):
            for name, (_, run) in ways.items():
                r = run(Path(tmp) / "run")
                if name not in best or r[0] < best[name][0]:
                    best[name] = r
    t = Table("batch_frames", f"{SCENE.name} at {res}, a {n}-frame orbit, EXR out: frames per second, best of "
              f"{a.repeat} rounds",
              [("way", ""), ("frames/s", "{:.2f}"), ("ms/frame", "{:.1f}"), ("render ms", "{:.1f}"),
               ("write ms", "{:.1f}"), ("write share", "{:.0%}"), ("start s", "{:.2f}")])
    for name, r in best.items():
        wall, render_s, write_s = r[:3]
        share = max(0.0, 1 - render_s / wall) if ways[name][0] else None
        t.add(name, n / wall, 1e3 * wall / n, 1e3 * render_s / n, 1e3 * write_s / n, share,
              r[3] if "Dask" in name else None)
    emit(a, [t], settings={"res": a.res, "frames": n, "repeat": a.repeat, "cores": CORES})


if __name__ == "__main__":
    main()
