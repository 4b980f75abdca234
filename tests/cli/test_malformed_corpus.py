"""The malformed corpus (malformed_corpus.py) against the CLI: every case exits 2 with
FILE:LINE in its message and leaves no output file, or (where the case may still be a
valid scene) renders; none crashes, hangs or exits 1.

The whole corpus takes minutes; the suite runs a fixed sample of each category (every case
of the small ones). CONETRACE_CORPUS=all runs every case, CONETRACE_CORPUS=N samples N per
category. Under a sanitized build (CONETRACE_SANITIZED) the sample is smaller.
"""
import os
import random
import subprocess
from concurrent.futures import ThreadPoolExecutor

import pytest

import malformed_corpus

PER_CATEGORY = 8 if os.environ.get("CONETRACE_SANITIZED") else 24
OUTPUT = "out.exr"

def sample(cases):
    setting = os.environ.get("CONETRACE_CORPUS", "")
    if setting == "all":
        return cases
    n = int(setting) if setting.isdigit() else PER_CATEGORY
    return cases if len(cases) <= n else random.Random(13).sample(cases, n)


ALL = malformed_corpus.generate()
CATEGORIES = sorted({c.category for c in ALL})


def run_case(conetrace, folder, case):
    """None when the case behaved, else what went wrong."""
    work = folder / case.name
    work.mkdir()
    scene = work / case.filename
    scene.write_bytes(case.data)
    args = [str(conetrace), "render", str(scene), "-o", str(work / OUTPUT), "-q", "--threads", "1"]
    if not case.keep_resolution:
        args += ["--res", "8x8"]
    try:
        proc = subprocess.run(args, capture_output=True, timeout=60)
    except subprocess.TimeoutExpired:
        return "hung for 60 s"
    err = proc.stderr.decode("utf-8", "replace")
    left = sorted(p.name for p in work.iterdir() if p.name != case.filename)
    short = err.strip().splitlines()[0][:160] if err.strip() else ""
    if proc.returncode < 0 or "Sanitizer" in err or "runtime error" in err:
        return f"crashed (exit {proc.returncode}): {short}"
    if proc.returncode == 0:
        if case.expect == "error":
            return "exit 0 for a case that must be rejected"
        return None if left == [OUTPUT] else f"exit 0 but the folder holds {left}"
    if proc.returncode != 2:
        return f"exit {proc.returncode}: {short}"
    if f"{scene}:" not in err or not err.split(f"{scene}:", 1)[1][:1].isdigit():
        return f"exit 2 without FILE:LINE: {short}"
    if left:
        return f"exit 2 but left {left}"
    return None


def run_cases(conetrace, tmp_path, cases):
    with ThreadPoolExecutor(max_workers=os.cpu_count() or 2) as pool:
        results = list(pool.map(lambda c: (c, run_case(conetrace, tmp_path, c)), cases))
    return [f"{c.filename}: {why}" for c, why in results if why]


@pytest.mark.parametrize("category", CATEGORIES)
def test_corpus(conetrace, tmp_path, category):
    cases = sample([c for c in ALL if c.category == category])
    failures = run_cases(conetrace, tmp_path, cases)
    assert not failures, f"{len(failures)} of {len(cases)} cases failed:\n" + "\n".join(failures[:30])


def test_corpus_is_large_and_varied():
    counts = {k: sum(c.category == k for c in ALL) for k in CATEGORIES}
    assert len(ALL) > 5000, counts
    assert all(n > 0 for n in counts.values()), counts
    assert set(counts) == {"bom", "garbage", "huge", "nesting", "nonfinite", "sizes", "truncated", "types"}
