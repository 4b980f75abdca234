"""conetrace.sweep: specs checked before any job runs (errors at the spec's line), one row
per job whatever is killed (the driver, a worker) or runs at once (two drivers, a locked
database), failed and timed-out jobs recorded while the rest finish, the same table from
the local backend and a two-worker Dask LocalCluster, export and plot. Renders are 16x16
or 32x32 of six_spheres, so that the whole file takes seconds; no assertion times."""
import json
import os
import re
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import pytest

from conetrace.sweep import SpecError, driver
from conetrace.sweep.__main__ import main
from conetrace.sweep.local_backend import LocalBackend

ROOT = Path(__file__).resolve().parents[2]
SIX = ROOT / "scenes" / "six_spheres.json"
WAIT_S = 240  # a generous bound for a subprocess on a loaded machine: never a measured time


def write_spec(folder, text):
    (folder / "six_spheres.json").write_text(SIX.read_text())
    spec = folder / "spec.yaml"
    spec.write_text(text)
    return spec


SMALL = """\
scenes: [six_spheres.json]
options: {res: 16x16, accel: brute}
axes:
  footprint: [paper, equal-area, half-pixel]
  coverage: [exact, approx]
"""


def rows(db):
    with sqlite3.connect(db) as c:
        c.row_factory = sqlite3.Row
        return [dict(r) for r in c.execute("SELECT * FROM jobs")]


def run_local(spec, jobs=2, **kw):
    backend = LocalBackend(jobs=jobs)
    try:
        return driver.run(str(spec), backend, show_progress=False, out=open(os.devnull, "w"), **kw)
    finally:
        backend.close()


def sweep(*args, **kw):
    return subprocess.run([sys.executable, "-m", "conetrace.sweep", *map(str, args)], capture_output=True,
                          text=True, timeout=WAIT_S, **kw)


def start_sweep(*args):
    return subprocess.Popen([sys.executable, "-m", "conetrace.sweep", *map(str, args), "--no-progress"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)


def wait_for_rows(db, n, proc):
    deadline = time.monotonic() + WAIT_S
    while time.monotonic() < deadline:
        if os.path.exists(db):
            try:
                if len(rows(db)) >= n:
                    return
            except sqlite3.OperationalError:
                pass
        assert proc.poll() is None, proc.stderr.read()
        time.sleep(0.02)
    pytest.fail(f"{db}: fewer than {n} rows after {WAIT_S} s")


def assert_every_job_once(spec, db):
    _, jobs, _ = driver.plan(str(spec))
    keys = [r["key"] for r in rows(db)]
    assert len(keys) == len(set(keys))
    assert sorted(keys) == sorted(j.key for j in jobs)


# --- specs ---------------------------------------------------------------------------


@pytest.mark.parametrize("text,where,message", [
    ("scenes: [six_spheres.json]\naxes:\n  footprnt: [paper]\n", "3:3", "did you mean 'footprint'"),
    ("scenes: [six_spheres.json]\naxes:\n  footprint: [paper, wide]\n", "3:22", "footprint takes one of"),
    ("scenes: [six_spheres.json]\naxes:\n  spp: [1, 0]\n", "3:12", "spp must be in [1, 65536]"),
    ("scenes: [six_spheres.json]\naxes:\n  warnock: [true, 1]\n", "3:19", "warnock is a flag"),
    ("scenes: [six_spheres.json]\noptions:\n  res: big\n", "3:8", "res takes WIDTHxHEIGHT"),
    ("scenes: [six_spheres.json, nowhere.json]\n", "1:28", "no scene file nowhere.json"),
    ("scenes: [six_spheres.json]\naxes:\n  D.resolutoin: [[8, 8]]\n", "3:3", "declares no param 'resolutoin'"),
    ("scenes: [six_spheres.json]\naxes:\n  output: [a.exr]\n", "3:3", "an option of the CLI only"),
    ("scenes: [six_spheres.json]\nrepeat: 2\n", "2:1", "did you mean 'repeats'"),
    ("scenes: [six_spheres.json]\naxes:\n  spp: {from: 1, to: 8}\n", "3:8", "needs one of 'step'"),
    ("scenes: [six_spheres.json]\naxes:\n  spp: [1, 2]\nimages: out/{scene}.png\n", "4:9",
     "two jobs would write one image: the pattern needs {key} or {spp}"),
    ('{"scenes": ["six_spheres.json"],\n "axes": {"mode": ["cone",\n  "rays"]}}\n', "3:3", "mode takes one of"),
    ("scenes: [six_spheres.json\n", "2:1", ""),
])
def test_a_bad_spec_is_an_error_at_its_line(tmp_path, text, where, message):
    spec = write_spec(tmp_path, text)
    with pytest.raises(SpecError) as e:
        driver.plan(str(spec))
    assert str(e.value).startswith(f"{spec}:{where}: "), str(e.value)
    assert message in str(e.value)


def test_a_bad_spec_fails_before_any_job_runs(tmp_path):
    spec = write_spec(tmp_path, SMALL + "  spp: [1, 2, -4]\n")
    r = sweep("run", spec)
    assert r.returncode == 2
    assert f"{spec}:6:15: spp must be in" in r.stderr
    assert not (tmp_path / "spec.sqlite").exists()


def test_ranges_and_defaults_expand_to_distinct_jobs(tmp_path):
    spec = write_spec(tmp_path, "scenes: [six_spheres.json]\naxes:\n  warnock_min_block: {from: 1, to: 16, factor: 2}\n"
                      "  hitlist: [32, 32, 16]\nrepeats: 2\n")
    s, jobs, _ = driver.plan(str(spec))
    assert dict(s.axes)["warnock_min_block"] == [1, 2, 4, 8, 16]
    assert len(jobs) == 5 * 2 * 2  # hitlist 32 listed twice is one job
    # Naming an option at its default is the same job as leaving it out.
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    plain = write_spec(tmp_path / "a", "scenes: [six_spheres.json]\n")
    explicit = write_spec(tmp_path / "b", "scenes: [six_spheres.json]\noptions: {hitlist: 32, spp: 1}\n")
    keys_plain = [j.key for j in driver.plan(str(plain))[1]]
    assert keys_plain == [j.key for j in driver.plan(str(explicit))[1]]


# --- running ---------------------------------------------------------------------------


def test_a_sweep_records_every_job_and_a_rerun_skips_them(tmp_path):
    spec = write_spec(tmp_path, SMALL + "reference: {mode: ray, spp: 4, footprint: paper, coverage: exact}\n"
                      "images: img/{scene}_{footprint}_{coverage}_{repeat}.png\n")
    s = run_local(spec)
    assert (s["jobs"], s["done"], s["failed"], s["ran"]) == (6, 6, 0, 6)
    got = rows(tmp_path / "spec.sqlite")
    assert_every_job_once(spec, tmp_path / "spec.sqlite")
    for r in got:
        params = json.loads(r["params"])
        counters = json.loads(r["counters"])
        assert r["status"] == "done" and r["error"] is None
        # A cone per pixel but those of Warnock's background blocks (--driver auto: six spheres).
        stats = json.loads(r["stats"])
        background = stats["warnock"]["background_pixels"] if stats["driver"]["chosen"] == "warnock" else 0
        assert stats["counters"]["by_kind"]["primary"]["cones"] + background == 256
        assert counters["cones"] == r["cones"] and r["hits"] == counters["hits"] > 0
        assert 0 < r["rel_rmse"] < 1 and 0 < r["mean_abs_error"] < 1
        assert Path(r["image"]).name == f"six_spheres_{params['footprint']}_{params['coverage']}_0.png"
        assert Path(r["image"]).exists()
        assert json.loads(r["stats"])["settings"]["footprint"] == params["footprint"]
    assert len(list((tmp_path / "spec.refs").glob("*.npy"))) == 1  # one reference for all six
    again = run_local(spec)
    assert (again["done"], again["ran"]) == (6, 0)
    assert len(rows(tmp_path / "spec.sqlite")) == 6


def test_export_status_and_plot(tmp_path, capsys):
    def sweep_here(*args):  # in this process: pandas and matplotlib imported once
        code = main([str(a) for a in args])
        out = capsys.readouterr()
        return code, out.out, out.err

    spec = write_spec(tmp_path, SMALL)
    assert "6 pending" in sweep_here("status", spec)[1]
    run_local(spec)
    assert "6 jobs: 6 done, 0 failed, 0 pending" in sweep_here("status", spec)[1]
    code, out, err = sweep_here("export", spec, "--csv", tmp_path / "t.csv", "--parquet", tmp_path / "t.parquet")
    assert code == 0, err
    import pandas as pd
    for table in (pd.read_csv(tmp_path / "t.csv"), pd.read_parquet(tmp_path / "t.parquet")):
        assert len(table) == 6
        assert {"footprint", "coverage", "res", "counters.hits", "counters.by_kind.primary.cones",
                "time.render_s", "settings.footprint"} <= set(table.columns)
        assert (table["footprint"] == table["settings.footprint"]).all()
    for ext in ("png", "svg"):
        out = tmp_path / f"p.{ext}"
        code, _, err = sweep_here("plot", spec, "--x", "footprint", "--y", "counters.coverage_evals", "--hue",
                                  "coverage", "--logy", "-o", out)
        assert code == 0, err
        assert out.stat().st_size > 1000
    with pytest.raises(SystemExit, match="did you mean 'footprint'"):
        sweep_here("plot", spec, "--x", "footprnt", "--y", "hits", "-o", tmp_path / "q.png")


def test_a_failing_job_is_recorded_and_the_rest_finish(tmp_path):
    spec = write_spec(tmp_path, "scenes: [six_spheres.json]\noptions: {mode: ray}\naxes:\n"
                      "  D.resolution: [[16, 16], [0, 0], [8, 8]]\n  max_rays: [1, 4294967296]\n")
    s = run_local(spec)
    assert (s["jobs"], s["done"], s["failed"]) == (6, 2, 4)
    by = {(tuple(json.loads(r["params"])["D.resolution"]), json.loads(r["params"])["max_rays"]): r
          for r in rows(tmp_path / "spec.sqlite")}
    assert "resolution width must be an integer" in by[(0, 0), 4294967296]["error"]
    assert "over the limit of 1" in by[(16, 16), 1]["error"]
    assert by[(16, 16), 4294967296]["status"] == by[(8, 8), 4294967296]["status"] == "done"
    # Failed jobs are kept as they are unless asked for, then run again (and fail again).
    assert run_local(spec)["ran"] == 0
    assert run_local(spec, retry_failed=True)["ran"] == 4
    assert len(rows(tmp_path / "spec.sqlite")) == 6


def test_a_job_past_its_time_limit_fails_and_the_sweep_goes_on(tmp_path):
    # 64x64 rays x 65536 samples: a minute or more anywhere; the limit stops it at 3 s.
    spec = write_spec(tmp_path, "scenes: [six_spheres.json]\noptions: {res: 64x64, mode: ray}\ntime_limit: 3\n"
                      "axes:\n  spp: [1, 65536, 2]\n")
    s = run_local(spec, jobs=1)
    assert (s["done"], s["failed"]) == (2, 1)
    failed = [r for r in rows(tmp_path / "spec.sqlite") if r["status"] == "failed"]
    assert json.loads(failed[0]["params"])["spp"] == 65536
    assert "past its time limit of 3 s" in failed[0]["error"]


def worker_pids(pid):
    """The sweep worker processes the driver `pid` started."""
    found = []
    for task in Path(f"/proc/{pid}/task").iterdir():
        try:
            children = (task / "children").read_text().split()
        except OSError:
            continue
        for child in children:
            try:
                if b"conetrace.sweep.worker" in Path(f"/proc/{child}/cmdline").read_bytes():
                    found.append(int(child))
            except OSError:
                pass
    return found


MANY = """\
scenes: [six_spheres.json]
options: {res: 32x32, mode: ray}
axes:
  spp: {from: 1, to: 20, step: 1}
  shadow_rays: [1, 2]
"""


def test_killing_the_driver_then_running_again_gives_every_job_once(tmp_path):
    spec = write_spec(tmp_path, MANY)
    db = tmp_path / "spec.sqlite"
    p = start_sweep("run", spec, "--jobs", "1")
    wait_for_rows(db, 3, p)
    p.send_signal(signal.SIGKILL)
    p.wait(timeout=WAIT_S)
    assert len(rows(db)) < 40  # it was killed mid-sweep
    r = sweep("run", spec, "--no-progress")
    assert r.returncode == 0, r.stderr
    assert_every_job_once(spec, db)
    assert all(row["status"] == "done" for row in rows(db))


def test_killing_a_worker_fails_its_job_alone(tmp_path):
    spec = write_spec(tmp_path, MANY)
    db = tmp_path / "spec.sqlite"
    p = start_sweep("run", spec, "--jobs", "2")
    wait_for_rows(db, 2, p)
    pids = worker_pids(p.pid)
    assert pids
    os.kill(pids[0], signal.SIGKILL)
    p.wait(timeout=WAIT_S)
    assert_every_job_once(spec, db)
    failed = [r for r in rows(db) if r["status"] == "failed"]
    assert len(failed) <= 1  # the job it was running, if it was in one
    for r in failed:
        # in its job, or while it was starting for one (the runner restarts a worker per job
        # after a death; a busy machine can keep one starting while the other has done two)
        assert re.search(r"died( while starting)? \(killed by SIGKILL\)", r["error"]), r["error"]
    assert p.returncode == (1 if failed else 0)
    r = sweep("run", spec, "--retry-failed", "--no-progress")
    assert r.returncode == 0, r.stderr
    assert_every_job_once(spec, db)
    assert all(row["status"] == "done" for row in rows(db))


def test_a_worker_killed_while_starting_fails_its_job_naming_the_kill(monkeypatch):
    # The kill lands between the worker's start and its hello, which a busy machine makes
    # a wide window (the race the test above can hit); the job fails and says why.
    from conetrace.sweep import runner as runner_module
    r = runner_module.Runner(threads=1)
    real_select = runner_module.select.select

    def kill_then_wait(*args):
        if r.proc is not None and r.jobs_run == 0:
            r.proc.kill()
        return real_select(*args)

    monkeypatch.setattr(runner_module.select, "select", kill_then_wait)
    result = r.run({"never": "sent"}, time_limit=WAIT_S)
    r.stop()
    assert result["status"] == "failed"
    assert result["error"] == "a worker died while starting (killed by SIGKILL)"


def test_two_drivers_on_one_database_record_each_job_once(tmp_path):
    spec = write_spec(tmp_path, MANY)
    db = tmp_path / "spec.sqlite"
    drivers = [start_sweep("run", spec, "--jobs", "1") for _ in range(2)]
    for p in drivers:
        p.wait(timeout=WAIT_S)
        assert p.returncode == 0, p.stderr.read()
    assert_every_job_once(spec, db)


def test_a_locked_database_delays_rows_without_losing_them(tmp_path):
    spec = write_spec(tmp_path, SMALL)
    db = tmp_path / "spec.sqlite"
    p = start_sweep("run", spec, "--jobs", "1")
    wait_for_rows(db, 1, p)
    lock = sqlite3.connect(db, isolation_level=None)
    lock.execute("BEGIN EXCLUSIVE")  # another process holds the database: writers wait
    time.sleep(1.0)
    lock.execute("COMMIT")
    lock.close()
    p.wait(timeout=WAIT_S)
    assert p.returncode == 0, p.stderr.read()
    assert_every_job_once(spec, db)


# --- Dask ------------------------------------------------------------------------------


@pytest.fixture
def dask_backend():
    from conetrace.sweep.dask_backend import DaskBackend
    backend = DaskBackend(workers=2)
    yield backend
    backend.close()


def test_a_two_worker_local_cluster_gives_the_local_table(tmp_path, dask_backend):
    spec = write_spec(tmp_path, SMALL + "reference: {mode: ray, spp: 4, footprint: paper, coverage: exact}\n")
    local_db, dask_db = tmp_path / "local.sqlite", tmp_path / "dask.sqlite"
    run_local(spec, db_path=str(local_db))
    s = driver.run(str(spec), dask_backend, db_path=str(dask_db), show_progress=False, out=open(os.devnull, "w"))
    assert (s["done"], s["failed"]) == (6, 0)

    def table(db):
        return {r["key"]: (r["params"], r["counters"], r["status"], r["rel_rmse"], r["mean_abs_error"])
                for r in rows(db)}
    assert table(local_db) == table(dask_db)


# --- generated scenes ------------------------------------------------------------------


def test_generated_scenes_are_made_once_and_keyed_by_their_program(tmp_path):
    spec = write_spec(tmp_path, f"""\
scenes:
  - generate: [{ROOT / 'tools' / 'sphereflake'}, "{{depth}}"]
    format: nff
options: {{res: 16x16}}
axes:
  G.depth: [0, 1, 99]
  accel: [brute, embree-box]
""")
    s = run_local(spec)
    assert (s["done"], s["failed"]) == (4, 2)
    by = {(json.loads(r["params"])["G.depth"], json.loads(r["params"])["accel"]): r
          for r in rows(tmp_path / "spec.sqlite")}
    for accel in ("brute", "embree-box"):
        assert json.loads(by[0, accel]["stats"])["scene"]["spheres"] == 1
        assert json.loads(by[1, accel]["stats"])["scene"]["spheres"] == 10
        assert "generator failed" in by[99, accel]["error"] and "depth must be 0..8" in by[99, accel]["error"]
    assert len(list((tmp_path / "spec.scenes").glob("*.nff"))) == 2
    # Planning runs nothing: the keys come from the program and its arguments.
    assert [j.key for j in driver.plan(str(spec))[1]] == [j.key for j in driver.plan(str(spec))[1]]
    assert run_local(spec)["ran"] == 0


@pytest.mark.parametrize("scene,axes,where,message", [
    ("{generate: [nowhere, '{depth}'], format: nff}", "G.depth: [1]", "2:17", "no program nowhere"),
    ("{generate: [SF, '{depth}'], format: xyz}", "G.depth: [1]", "2:", "the format is one of"),
    ("{generate: [SF, '{depth}'], format: nff}", "accel: [brute]", "2:5", "takes {depth}: give G.depth"),
    ("{generate: [SF, '{depth}'], format: nff}", "G.depth: [1]\n  G.size: [2]", "5:3", "field of no generated"),
])
def test_a_bad_generated_scene_is_an_error_at_its_line(tmp_path, scene, axes, where, message):
    scene = scene.replace("SF", str(ROOT / "tools" / "sphereflake"))
    spec = write_spec(tmp_path, f"scenes:\n  - {scene}\naxes:\n  {axes}\n")
    with pytest.raises(SpecError) as e:
        driver.plan(str(spec))
    assert str(e.value).startswith(f"{spec}:{where}"), str(e.value)
    assert message in str(e.value)


# --- errors against the reference ------------------------------------------------------


def test_errors_per_channel_against_known_images():
    import numpy as np

    from conetrace.sweep.worker import errors_against

    ref = np.full((8, 8, 4), 0.5, dtype=np.float32)
    image = ref.copy()
    image[:, :, 0] += 0.1  # R off by 0.1 everywhere
    image[:4, :, 3] = 0.0  # alpha off by 0.5 in half the pixels
    e = errors_against(image, ref)
    assert e["rel_rmse_r"] == pytest.approx(0.2) and e["mean_abs_error_r"] == pytest.approx(0.1)
    assert e["rel_rmse_g"] == e["rel_rmse_b"] == 0 == e["mean_abs_error_g"]
    assert e["rel_rmse_a"] == pytest.approx(np.sqrt(0.5 * 0.25) / 0.5) and e["mean_abs_error_a"] == pytest.approx(0.25)
    # The RGB columns as before: alpha plays no part in them.
    assert e["rel_rmse"] == pytest.approx(np.sqrt(0.01 / 3) / 0.5) and e["mean_abs_error"] == pytest.approx(0.1 / 3)
    legacy = errors_against(image, ref[:, :, :3])  # a reference cached with R, G, B only
    assert legacy["rel_rmse_a"] is None and legacy["rel_rmse_r"] == pytest.approx(0.2)


def test_flip_is_zero_for_the_reference_itself_and_grows_with_the_difference():
    pytest.importorskip("flip_evaluator", reason="pip install flip-evaluator")
    import numpy as np

    from conetrace.sweep.worker import flip_errors

    rng = np.random.default_rng(1)
    ref = rng.uniform(0, 1, (32, 32, 4)).astype(np.float32)
    assert flip_errors(ref, ref)["flip"] == 0
    near, far = ref.copy(), ref.copy()
    near[:, :, :3] += 0.02
    far[:, :, :3] += 0.2
    assert 0 < flip_errors(near, ref)["flip"] < flip_errors(far, ref)["flip"] <= 1
    bright = ref * 4  # beyond 1: clamped, as an LDR display shows it
    assert flip_errors(np.clip(bright, 0, 1), ref)["flip"] == pytest.approx(flip_errors(bright, ref)["flip"])


def test_a_sweep_with_a_reference_records_errors_per_channel_and_flip(tmp_path, monkeypatch):
    spec = write_spec(tmp_path, "scenes: [six_spheres.json]\noptions: {res: 16x16, accel: brute}\n"
                      "axes:\n  coverage: [exact, approx]\nreference: {mode: ray, spp: 16, coverage: exact}\n")
    run_local(spec)
    got = rows(tmp_path / "spec.sqlite")
    assert len(got) == 2
    try:
        import flip_evaluator  # noqa: F401
        has_flip = True
    except ImportError:
        has_flip = False
    for r in got:
        assert r["mean_abs_error"] == pytest.approx(
            (r["mean_abs_error_r"] + r["mean_abs_error_g"] + r["mean_abs_error_b"]) / 3)
        assert 0 < r["rel_rmse_a"] < 1  # cone mode's coverage against ray mode's 16 samples: the edges differ
        assert (0 < r["flip"] < 1) if has_flip else r["flip"] is None
    # A database made before these columns were added gets them, its old rows NULL there.
    old = tmp_path / "old.sqlite"
    with sqlite3.connect(old) as c:
        c.execute("CREATE TABLE jobs (key TEXT PRIMARY KEY, status TEXT, rel_rmse REAL)")
        c.execute("INSERT INTO jobs VALUES ('k', 'done', 0.5)")
    from conetrace.sweep.database import Database
    Database(str(old)).close()
    (r,) = rows(old)
    assert r["rel_rmse"] == 0.5 and r["flip"] is None and "mean_abs_error_a" in r


def test_the_sweep_says_once_how_to_get_flip_when_flip_evaluator_is_missing(tmp_path):
    spec = write_spec(tmp_path, "scenes: [six_spheres.json]\noptions: {res: 16x16, accel: brute}\n"
                      "axes:\n  coverage: [exact, approx]\nreference: {mode: ray, spp: 4, coverage: exact}\n")
    # A module path where flip_evaluator cannot be imported, ahead of the rest.
    blocker = tmp_path / "block"
    blocker.mkdir()
    (blocker / "flip_evaluator.py").write_text("raise ImportError('blocked by the test')\n")
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(blocker), os.environ.get("PYTHONPATH", "")]))
    r = sweep("run", spec, "--jobs", "1", env=env)
    assert r.returncode == 0, r.stderr
    assert r.stderr.count("pip install flip-evaluator") == 1, r.stderr
    assert all(row["flip"] is None and row["rel_rmse"] > 0 for row in rows(tmp_path / "spec.sqlite"))


def test_axes_as_a_list_of_groups_are_the_union_of_their_products(tmp_path):
    spec = write_spec(tmp_path, "scenes: [six_spheres.json]\noptions: {res: 16x16}\naxes:\n"
                      "  - {coverage: [exact, approx], hitlist: [8, 32]}\n"
                      "  - {mode: [ray], spp: {from: 1, to: 16, factor: 4}}\n"
                      "  - {coverage: [exact]}\n"  # the default: a job of the first group already
                      "images: img/{scene}_{mode}_{coverage}_{hitlist}_{spp}.png\n")
    s, jobs, _ = driver.plan(str(spec))
    assert [len(g) for g in s.groups] == [2, 2, 1]
    assert len(jobs) == 4 + 3
    assert [j.params.get("spp") for j in jobs] == [None] * 4 + [1, 4, 16]
    # An axis of another group takes its default in the image's name.
    assert Path(jobs[0].image).name == "six_spheres_cone_exact_8_1.png"
    assert Path(jobs[-1].image).name == "six_spheres_ray_exact_32_16.png"
    assert len({j.image for j in jobs}) == len(jobs)
    bad = write_spec(tmp_path, "scenes: [six_spheres.json]\naxes:\n  - {coverage: [exact]}\n  - [spp, 4]\n")
    with pytest.raises(SpecError, match=r"spec.yaml:4:5: a group of 'axes' must be a mapping"):
        driver.plan(str(bad))
    clash = write_spec(tmp_path, "scenes: [six_spheres.json]\naxes:\n  - {spp: [1, 2]}\n"
                       "images: img/{scene}.png\n")
    with pytest.raises(SpecError, match=r"needs \{key\} or \{spp\}"):
        driver.plan(str(clash))


# --- the trade: Pareto front, equal-error speedup, the suite's specs -------------------


def test_the_pareto_front_of_known_points():
    from conetrace.sweep.trade import pareto_front

    points = [(1.0, 0.5), (2.0, 0.2), (2.0, 0.3), (3.0, 0.2), (0.5, 0.9), (4.0, 0.05), (5.0, 0.05), (2.0, 0.2)]
    # (2, 0.3) is beaten by (2, 0.2); (3, 0.2) and (5, 0.05) are as wrong and slower; the
    # second (2, 0.2) is the first one again.
    assert pareto_front(points) == [4, 0, 1, 5]
    assert pareto_front([]) == [] and pareto_front([(1.0, 1.0)]) == [0]


def test_the_equal_error_interpolation_on_a_synthetic_curve():
    from conetrace.sweep.trade import ray_time_at_error, speedups

    # error = 0.4 / sqrt(spp), time = 0.01 * spp: straight lines in log-log.
    rays = [{"spp": s, "error": 0.4 / s ** 0.5, "time": 0.01 * s} for s in (1, 4, 16, 64)]
    at = ray_time_at_error(rays, 0.1)  # reached at 16 spp exactly
    assert at["where"] == "between" and at["spp"] == pytest.approx(16) and at["time"] == pytest.approx(0.16)
    at = ray_time_at_error(rays, 0.4 / 8 ** 0.5)  # between 4 and 16, at 8
    assert at["spp"] == pytest.approx(8) and at["time"] == pytest.approx(0.08)
    assert ray_time_at_error(rays, 0.5)["where"] == "below"
    assert ray_time_at_error(rays, 0.01)["where"] == "above"
    configs = [dict(c, ray=True, name=f"mode=ray spp={c['spp']}") for c in rays] + [
        {"name": "default", "ray": False, "spp": 1, "time": 0.02, "error": 0.1},
        {"name": "coverage=approx", "ray": False, "spp": 1, "time": 0.01, "error": 0.5},
        {"name": "hitlist=64", "ray": False, "spp": 1, "time": 0.04, "error": 0.001}]
    rows = {r["name"]: r for r in speedups(configs)}
    assert [r["name"] for r in speedups(configs)] == ["coverage=approx", "default", "hitlist=64"]  # by time
    assert rows["default"]["speedup"] == pytest.approx(0.16 / 0.02) and rows["default"]["bound"] is None
    # Ray mode is better at its fewest spp: at most its time at 1 spp over cone mode's.
    assert rows["coverage=approx"]["bound"] == "at most" and rows["coverage=approx"]["speedup"] == pytest.approx(1)
    assert rows["hitlist=64"]["bound"] == "at least" and rows["hitlist=64"]["speedup"] == pytest.approx(0.64 / 0.04)


def test_configurations_are_named_by_their_settings_away_from_the_defaults():
    from conetrace.sweep.trade import config_name, scene_name

    assert config_name({"scene": "a.json", "repeat": 0, "res": "8x8", "coverage": "exact", "hitlist": 32}) == "default"
    assert config_name({"spp": 64, "mode": "ray", "bounces": 4, "D.light_squares": [1, 1, 1]}) == \
        "mode=ray spp=64 bounces=4"
    assert scene_name("../six_spheres.json") == "six_spheres"
    assert scene_name("../../tools/bench/diffuse_spd.py teapot") == "diffuse_spd_teapot"


@pytest.mark.parametrize("name", ["trade.yaml", "trade_boards.yaml"])
def test_the_trade_suites_specs_pass_the_checker_with_one_reference_per_scene(name):
    spec, jobs, _ = driver.plan(str(ROOT / "scenes" / "sweeps" / name))
    assert len(spec.scenes) == 3
    by_scene = {}
    for j in jobs:
        by_scene.setdefault(j.scene_label, []).append(j)
    for label, js in by_scene.items():
        assert len({j.reference["key"] for j in js}) == 1, label  # every axis named in the reference
        modes = [j.options.get("mode", "cone") for j in js]
        assert [j.options["spp"] for j in js if j.options.get("mode") == "ray"] == [2 ** i for i in range(11)]
        assert modes.count("cone") > 20 and all(j.reference["options"]["spp"] > 1024 for j in js)


def test_plot_pareto_and_speedup_of_a_tiny_trade(tmp_path, capsys):
    spec = write_spec(tmp_path, "scenes: [six_spheres.json]\noptions: {res: 16x16}\naxes:\n"
                      "  - {coverage: [exact, approx]}\n  - {mode: [ray], spp: [1, 4, 16]}\n"
                      "reference: {mode: ray, spp: 64, coverage: exact}\n")
    s = run_local(spec)
    assert s["done"] == 5
    for ext in ("png", "svg"):
        assert main(["plot", str(spec), "--pareto", "-o", str(tmp_path / f"p.{ext}")]) == 0
        assert (tmp_path / f"p.{ext}").stat().st_size > 1000
    capsys.readouterr()
    assert main(["speedup", str(spec), "-o", str(tmp_path / "s.md")]) == 0
    out = capsys.readouterr().out
    assert "### six_spheres" in out and "| default |" in out and "| coverage=approx |" in out
    assert "ray mode: 1 spp" in out and "16 spp" in out
    assert (tmp_path / "s.md").read_text().strip() == out.strip()
    with pytest.raises(SystemExit, match="give --x COL and --y COL"):
        main(["plot", str(spec), "-o", str(tmp_path / "q.png")])
