#!/usr/bin/env python3
"""Writes BENCHMARKS.md: runs every benchmark script of tools/bench (each with --json),
records the commit, the machine and its load average before and after every step, and
assembles the tables, the command that made each, and the targets of issues 2 to 4 as
computed from this run's numbers. Build Release first (tools/test, or a build/ configured
with -DCONETRACE_TESTS=ON -DCONETRACE_BENCHMARKS=ON: it needs conetrace, test_coverage,
test_extremes, bench_coverage and bench_culling). About 65 minutes on this 2-core machine
(2026-12-22, shared with builds; most of it shadows, warnock_513, scaling and driver; the
secondary and shadows references once per binary), without the optional step `peer`
(issue 18's Mitsuba 3 comparison, peer_equal_error.py: about 20 minutes for four scenes at
512x512), which runs only where mitsuba is installed in .venv/ and is skipped with a
message otherwise (or with --skip peer).

    python3 tools/bench/report.py [--out BENCHMARKS.md] [--runs out/bench] [--only spd,threads] [--skip peer]
                                  [--rerun secondary,threads] [--from-runs]

Each step's JSON and raw output go to RUNS/STEP.json and RUNS/STEP.log, and the run's own
record (commit, machine, times, loads) to RUNS/run.json; --from-runs writes the report from
those files again without measuring (after a change to this script's text).
"""
import argparse
import json
import subprocess
import sys
import time
from datetime import datetime, timezone
from pathlib import Path

from benchlib import BUILD_BIN, ROOT, Table, load_average, machine_facts
import report_text

BENCH = Path(__file__).resolve().parent
# (step, script and arguments). The order is the report's; the arguments are the defaults
# spelled out where a section's text depends on them.
STEPS = [
    ("coverage_accuracy", ["coverage_accuracy.py"]),
    # 3-9 s: three of the extremes suite's tests (tests/extremes), no plot (the report runs
    # without matplotlib; docs/extremes/extremes.png is made by extremes.py --plot).
    ("extremes", ["extremes.py"]),
    ("kernels", ["kernels.py", "--min-time", "0.5", "--repetitions", "3"]),
    # approx against exact: bench_coverage's coverage kernels again beside test_coverage's
    # error tables, and four renders at 256x256 (1m30s to 2m at load 5.5 to 6.8).
    ("approx", ["approx_trade.py", "--res", "256", "--repeat", "3", "--min-time", "0.5", "--repetitions", "3"]),
    ("default_scene", ["default_scene.py", "--res", "1024", "--repeat", "3"]),
    ("threads", ["threads.py", "--res", "1024", "--threads", "2", "--repeat", "5"]),
    ("spd", ["spd_table.py", "--res", "513", "--repeat", "5"]),
    ("culling", ["culling.py"]),
    ("scaling", ["scaling.py", "--res", "513,2049", "--max-depth", "6", "--repeat", "3"]),
    ("accuracy", ["accuracy.py", "--res", "513", "--spp", "256"]),
    ("warnock", ["warnock_table.py", "--res", "256,512,1024", "--spd-res", "129"]),
    # SPD at 513x513 too: brute force per pixel makes it the longest step (~7 minutes).
    ("warnock_513", ["warnock_table.py", "--res", "", "--spd-res", "513", "--min-blocks", ""]),
    # --driver auto against both drivers, default options (~6 minutes).
    ("driver", ["driver_table.py", "--res", "129,257,513", "--repeat", "3"]),
    # The figure2 reference took 17 minutes beside other builds (cached in out/bench/shadow_refs/
    # per binary); ray mode's rows, best of 3 up to 1,024 spp, take about as long again.
    ("shadows", ["shadows.py", "--res", "512", "--repeat", "3"]),
    # Its two references (1,024 spp x 16 rays per dull reflection) take most of its time;
    # cached like the shadows' references.
    ("secondary", ["secondary.py", "--res", "512", "--repeat", "3"]),
    # Needs the Python package in .venv/ (tools/test installs it); the script runs under it.
    ("python_overhead", ["python_overhead.py", "--res", "64", "--jobs", "200", "--cli-jobs", "40", "--repeat", "3"]),
    # The same jobs through conetrace.sweep (local 1 and 2 workers, a Dask LocalCluster of 2).
    ("sweep_overhead", ["sweep_overhead.py", "--res", "64", "--jobs", "200", "--cli-jobs", "40", "--repeat", "3"]),
    # A 64-frame orbit around six_spheres at 512x512, EXR out: serial, a batch, and a sweep's frames.
    ("batch_frames", ["batch_frames.py", "--res", "512", "--frames", "64", "--repeat", "2"]),
    # Optional: needs mitsuba in .venv/ (skipped with a message where it is not); both
    # renderers' references and Mitsuba's curves take most of its time.
    ("peer", ["peer_equal_error.py", "--res", "512", "--repeat", "3", "--plot", "docs/peer/equal_error.png"]),
]


def mitsuba_missing():
    """Why the peer step cannot run (None if it can): mitsuba must import in .venv/."""
    venv_python = ROOT / ".venv" / "bin" / "python"
    if not venv_python.is_file():
        return "no .venv/ (./tools/test makes it)"
    if subprocess.run([str(venv_python), "-c", "import mitsuba"], capture_output=True).returncode != 0:
        return ("mitsuba is not installed in .venv/: `.venv/bin/pip install mitsuba` (and, for its llvm_ad_rgb "
                "variant, `apt-get install libllvm19` on Debian 12)")
    return None


# Steps that need what the project does not install: a function giving why they are skipped.
OPTIONAL = {"peer": mitsuba_missing}


def git(*args):
    return subprocess.run(["git", "-C", str(ROOT), *args], capture_output=True, text=True).stdout.rstrip()


def package_versions(names):
    out = subprocess.run(["dpkg-query", "-W", "-f=${Package} ${Version}\n", *names], capture_output=True, text=True)
    return dict(line.split(" ", 1) for line in out.stdout.splitlines() if " " in line)


def build_facts():
    cache = ROOT / "build" / "CMakeCache.txt"
    facts = {}
    if cache.is_file():
        for line in cache.read_text().splitlines():
            for key in ("CMAKE_BUILD_TYPE", "CMAKE_CXX_COMPILER"):
                if line.startswith(key + ":"):
                    facts[key] = line.split("=", 1)[1]
    compiler = facts.get("CMAKE_CXX_COMPILER", "c++")
    version = subprocess.run([compiler, "--version"], capture_output=True, text=True).stdout.splitlines()
    return {"build_type": facts.get("CMAKE_BUILD_TYPE", "?"), "compiler": version[0] if version else compiler,
            "packages": package_versions(["libembree-dev", "libopenimageio-dev", "libopencolorio-dev",
                                          "libtbb-dev", "libcgal-dev"])}


def now():
    return datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M:%S UTC")


def measure(runs, steps, skip=()):
    """Runs each step into RUNS (but those in `skip`) and returns the run's record."""
    runs.mkdir(parents=True, exist_ok=True)
    changed = git("status", "--porcelain", "--untracked-files=no", "--", ".", ":!BENCHMARKS.md")
    # The code measured is named by the last commit outside tools/bench (the scripts' own
    # commits change nothing they measure, and a rebase of them keeps that commit).
    code = ["--", ".", ":(exclude)tools/bench", ":(exclude)BENCHMARKS.md"]
    record = {"commit": git("log", "-1", "--format=%h", *code), "commit_date": git("log", "-1", "--format=%cs", *code),
              "subject": git("log", "-1", "--format=%s", *code)[:100], "head": git("rev-parse", "--short", "HEAD"),
              "uncommitted": changed.splitlines(),
              "machine": machine_facts(), "build": build_facts(), "start": now(), "load_start": load_average(),
              "steps": {}}
    start = time.monotonic()
    for name, (script, *args) in steps:
        why = f"left out of this run (`--skip {name}`)" if name in skip else None
        why = why or (OPTIONAL[name]() if name in OPTIONAL else None)
        if why:
            print(f"== {name}: skipped: {why}", file=sys.stderr, flush=True)
            (runs / f"{name}.json").unlink(missing_ok=True)  # no table of an earlier run
            record["steps"][name] = {"start": now(), "skipped": why, "exit": 0, "seconds": 0,
                                     "load_start": load_average(), "load_end": load_average()}
            continue
        print(f"== {name}: {script} {' '.join(args)}", file=sys.stderr, flush=True)
        step = {"start": now(), "load_start": load_average()}
        t0 = time.monotonic()
        with open(runs / f"{name}.log", "w") as log:
            proc = subprocess.run([sys.executable, str(BENCH / script), *args, "--json", str(runs / f"{name}.json")],
                                  stdout=log, stderr=subprocess.STDOUT, cwd=ROOT)
        step.update(seconds=round(time.monotonic() - t0, 1), load_end=load_average(), exit=proc.returncode)
        if proc.returncode != 0:
            print(f"   {name} failed (exit {proc.returncode}): see {runs / (name + '.log')}", file=sys.stderr)
        record["steps"][name] = step
    record.update(end=now(), load_end=load_average(), seconds=round(time.monotonic() - start))
    (runs / "run.json").write_text(json.dumps(record, indent=1) + "\n")
    return record


def rerun(runs, names):
    """Measures `names` again into RUNS (see measure) and merges them into RUNS/run.json, each
    rerun step keeping its own commit and time (the report says which steps were rerun)."""
    record = json.loads((runs / "run.json").read_text())
    unknown = [n for n in names if n not in dict(STEPS)]
    if unknown:
        sys.exit(f"--rerun: no step {', '.join(unknown)}")
    again = measure(runs, [s for s in STEPS if s[0] in names])
    for name in names:
        record["steps"][name] = {**again["steps"][name], "rerun": {"commit": again["commit"], "head": again["head"],
                                                                    "subject": again["subject"],
                                                                    "uncommitted": again["uncommitted"]}}
    (runs / "run.json").write_text(json.dumps(record, indent=1) + "\n")
    return record


def load_results(runs, record):
    """Each step's document (command, settings, tables by key), for the steps that ran."""
    results = {}
    for name, step in record["steps"].items():
        path = runs / f"{name}.json"
        if step["exit"] == 0 and path.is_file():
            doc = json.loads(path.read_text())
            doc["tables"] = {t["key"]: Table.from_json(t) for t in doc["tables"]}
            doc["step"] = step
            results[name] = doc
    return results


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", type=Path, help="default BENCHMARKS.md, or RUNS/BENCHMARKS.md with --only")
    p.add_argument("--runs", type=Path, default=ROOT / "out" / "bench", help="where each step's JSON and log go")
    p.add_argument("--only", help="comma-separated steps to run (the report then holds only those)")
    p.add_argument("--skip", default="",
                   help="comma-separated steps to leave out, each reported as skipped (the report stays whole)")
    p.add_argument("--from-runs", action="store_true", help="write the report from RUNS without measuring")
    p.add_argument("--rerun", help="comma-separated steps to measure again into the last whole run in RUNS "
                   "(a failed step, one measured under load); the report names each rerun and its code")
    a = p.parse_args()
    steps = [s for s in STEPS if not a.only or s[0] in a.only.split(",")]
    if a.from_runs:
        record = json.loads((a.runs / "run.json").read_text())
    elif a.rerun:
        record = rerun(a.runs, a.rerun.split(","))
    else:
        missing = [b for b in ("conetrace", "test_coverage", "test_extremes", "bench_coverage", "bench_culling")
                   if not (BUILD_BIN / b).is_file()]
        if missing:
            sys.exit(f"missing in {BUILD_BIN}: {', '.join(missing)} (build Release with tests and benchmarks first)")
        unknown = set(filter(None, a.skip.split(","))) - {name for name, _ in STEPS}
        if unknown:
            sys.exit(f"--skip: no step {', '.join(sorted(unknown))}")
        record = measure(a.runs, steps, set(filter(None, a.skip.split(","))))
    whole = set(record["steps"]) == {name for name, _ in STEPS}
    out = a.out or (ROOT / "BENCHMARKS.md" if whole else a.runs / "BENCHMARKS.md")
    out.write_text(report_text.report(record, load_results(a.runs, record)))
    print(f"wrote {out} ({record['seconds'] // 60}m{record['seconds'] % 60:02d}s of measuring)", file=sys.stderr)
    failed = [n for n, s in record["steps"].items() if s["exit"] != 0]
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
