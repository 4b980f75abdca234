#!/usr/bin/env python3
"""Runs one libFuzzer target for a while on seeds drawn from the source tree.

    run_fuzz.py BINARY NAME --seconds S [--runs N] [--fresh] [--work DIR] [--jobs N]

NAME is the target's name (json, nff, obj, ply, off, scene_accel, coverage). The seeds are
made afresh in WORK/seeds-NAME from scenes/, tests/data/ and ../shared/spd/ (the SPD scenes
cut to their first few kilobytes, at a line end), beside the hand-written ones in
tests/fuzz/seeds/NAME/ and the regressions in tests/fuzz/regressions/NAME/, with the words of
tests/fuzz/dict/ (the format's keywords, numbers at the edges) to splice in. What the fuzzer
adds goes to WORK/corpus-NAME (kept between runs); a crash, a failed check, a timeout or an
out-of-memory goes to WORK/findings-NAME/ and the run exits non-zero. tests/fuzz/README.md
says how to turn a finding into a regression test.
"""
import argparse
import os
import shutil
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
SHARED = ROOT.parent / "shared"

# Longest input each target is given: enough for a scene with a few dozen entities.
MAX_LEN = {"json": 16384, "nff": 8192, "obj": 4096, "ply": 4096, "off": 4096,
           "scene_accel": 2048, "coverage": 160}


# libFuzzer's dictionaries (dict/): the format's words, and the numbers at the edges.
DICTS = {"json": ["json", "numbers"], "nff": ["nff", "numbers"], "obj": ["mesh", "numbers"],
         "ply": ["mesh", "numbers"], "off": ["mesh", "numbers"], "scene_accel": ["nff", "json", "numbers"],
         "coverage": []}


def make_dict(name, path):
    """The target's dictionaries joined in one file (libFuzzer takes one -dict), or None."""
    if not DICTS[name]:
        return None
    path.write_text("".join((HERE / "dict" / f"{d}.dict").read_text() for d in DICTS[name]))
    return path


def head(data, limit):
    """The first `limit` bytes of a text, cut after its last whole line."""
    if len(data) <= limit:
        return data
    cut = data.rfind(b"\n", 0, limit)
    return data[:cut + 1] if cut > 0 else data[:limit]


def source_files(name):
    """(file, byte limit) of the tree's own inputs that suit the target."""
    def files(folder, *patterns):
        return sorted(p for pattern in patterns for p in Path(folder).glob(pattern) if p.is_file())
    json = files(ROOT / "scenes", "*.json", "examples/*.json") + files(ROOT / "tests/data/schema", "*.json")
    nff = files(SHARED / "spd", "*.nff")
    meshes = files(ROOT / "tests/data", f"*.{name}") + files(ROOT / "scenes/examples", f"*.{name}")
    if name == "json":
        return [(p, MAX_LEN[name]) for p in json]
    if name == "nff":
        return [(p, MAX_LEN[name]) for p in nff]
    if name in ("obj", "ply", "off"):
        return [(p, MAX_LEN[name]) for p in meshes]
    if name == "scene_accel":
        return [(p, MAX_LEN[name]) for p in json + nff]
    return []


def make_seeds(name, folder):
    if folder.exists():
        shutil.rmtree(folder)
    folder.mkdir(parents=True)
    for i, (path, limit) in enumerate(source_files(name)):
        (folder / f"{i:03d}-{path.name}").write_bytes(head(path.read_bytes(), limit))
    return folder


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("binary")
    ap.add_argument("name", choices=sorted(MAX_LEN))
    ap.add_argument("--seconds", type=int, default=5)
    ap.add_argument("--work", type=Path, default=ROOT / "build-fuzz/tests/fuzz/runs")
    ap.add_argument("--jobs", type=int, default=1, help="fuzzing processes (libFuzzer -fork)")
    ap.add_argument("--seed", type=int, default=1, help="libFuzzer's random seed (0: a new one each run)")
    ap.add_argument("--runs", type=int, default=0,
                    help="stop after N inputs (with a fixed seed and --fresh, the same inputs every time)")
    ap.add_argument("--fresh", action="store_true", help="start from the seeds alone, not the kept corpus")
    a = ap.parse_args()

    seeds = make_seeds(a.name, a.work / f"seeds-{a.name}")
    corpus = a.work / f"corpus-{a.name}"
    findings = a.work / f"findings-{a.name}"
    if a.fresh and corpus.exists():
        shutil.rmtree(corpus)
    corpus.mkdir(parents=True, exist_ok=True)
    findings.mkdir(parents=True, exist_ok=True)
    dictionary = make_dict(a.name, a.work / f"{a.name}.dict")
    extra = [d for d in (HERE / "seeds" / a.name, HERE / "regressions" / a.name) if d.is_dir()]
    cmd = [a.binary, f"-max_total_time={a.seconds}", f"-max_len={MAX_LEN[a.name]}", f"-seed={a.seed}",
           "-timeout=20", "-rss_limit_mb=2048", "-print_final_stats=1", f"-artifact_prefix={findings}/",
           str(corpus), str(seeds), *map(str, extra)]
    if a.runs:
        cmd.insert(1, f"-runs={a.runs}")
    if dictionary:
        cmd.insert(1, f"-dict={dictionary}")
    if a.jobs > 1:
        cmd.insert(1, f"-fork={a.jobs}")
    env = dict(os.environ)
    env.setdefault("ASAN_OPTIONS", "abort_on_error=1:detect_leaks=1")
    env.setdefault("UBSAN_OPTIONS", "print_stacktrace=1:halt_on_error=1")
    env.setdefault("LSAN_OPTIONS", f"suppressions={ROOT / 'tests/lsan.supp'}")
    print(" ".join(cmd), flush=True)
    code = subprocess.run(cmd, env=env).returncode
    if code != 0:
        found = sorted(findings.iterdir())
        print(f"fuzz_{a.name}: finding(s) in {findings}: {[p.name for p in found]}", file=sys.stderr)
    return code


if __name__ == "__main__":
    sys.exit(main())
