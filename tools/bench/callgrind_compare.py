#!/usr/bin/env python3
"""Instructions executed (callgrind's Ir) by two conetrace builds on the same renders.

    python3 tools/bench/callgrind_compare.py BASE_BIN NEW_BIN [--jobs N] [--limit 1.02]

Each binary renders tetra, tree (../shared/spd) and six_spheres (scenes/) at 257x257,
per pixel and with --warnock, --threads 1, the default accel, under
`valgrind --tool=callgrind`. Counted is the render alone: callgrind dumps its counters
after ct::cli::begin_cancellable_render() and before ct::cli::end_cancellable_render(),
which bracket the render call, and the part between is the render's Ir (loading, the
accelerator's build, the libraries' start-up and the writing of the EXR are left out;
they are most of a six_spheres run). Where either binary lacks those functions the whole
run is compared instead, and the table says so.

Prints scene, mode, what was measured, Ir base, Ir new and new/base; exits 1 if any
ratio exceeds --limit (default 1.02). Needs valgrind (apt-get install -y valgrind).
--base-cache DIR keeps BASE_BIN's counts (keyed by a hash of the binary; they repeat to
within 3e-5) so that the next run against the same base runs only NEW_BIN.
"""
import argparse
import concurrent.futures
import json
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

from benchlib import ROOT, SHARED, binary_hash, table

SCENES = {"tetra": SHARED / "spd" / "tetra.nff", "tree": SHARED / "spd" / "tree.nff",
          "six_spheres": ROOT / "scenes" / "six_spheres.json"}
RENDER_START = "ct::cli::begin_cancellable_render()"
RENDER_END = "ct::cli::end_cancellable_render()"


def callgrind(binary, scene, warnock, out_dir):
    """(Ir of the render alone or None, Ir of the whole run) of one render."""
    out = out_dir / "callgrind.out"
    cmd = ["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}",
           f"--dump-after={RENDER_START}", f"--dump-before={RENDER_END}",
           str(binary), "render", str(scene), "--res", "257x257", "--threads", "1", "-q",
           "-o", str(out_dir / "image.exr")] + ["--warnock"] * warnock
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        sys.exit(f"failed: {' '.join(cmd)}\n{proc.stderr[-2000:]}")
    render_ir, whole_ir = None, 0
    for part in out_dir.glob("callgrind.out*"):
        text = part.read_text(errors="replace")
        ir = int(re.search(r"^(?:summary|totals): (\d+)", text, re.M).group(1))
        whole_ir += ir
        if f"Trigger: --dump-before={RENDER_END}" in text:
            render_ir = ir
    return render_ir, whole_ir


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("base", type=Path, help="the reference binary")
    p.add_argument("new", type=Path, help="the binary under test")
    p.add_argument("--jobs", type=int, default=2, help="callgrind runs at once (default 2)")
    p.add_argument("--base-cache", type=Path, help="keep BASE_BIN's counts in DIR/HASH/ and reuse them")
    p.add_argument("--limit", type=float, default=1.02, help="largest new/base ratio that passes (default 1.02)")
    a = p.parse_args()
    if not shutil.which("valgrind"):
        sys.exit("valgrind not found: apt-get install -y valgrind")
    for binary in (a.base, a.new):
        if not binary.is_file():
            sys.exit(f"no such binary: {binary}")
    runs = [(name, warnock, which) for name in SCENES for warnock in (False, True) for which in ("base", "new")]
    with tempfile.TemporaryDirectory() as tmp, concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
        cache = a.base_cache / binary_hash(a.base) if a.base_cache else None

        def run(key):
            name, warnock, which = key
            tag = f"callgrind-{name}-{'warnock' if warnock else 'pixel'}"
            cached = cache / f"{tag}.json" if cache and which == "base" else None
            if cached and cached.is_file():
                return tuple(json.loads(cached.read_text()))
            out_dir = Path(tmp) / f"{tag}-{which}"
            out_dir.mkdir()
            counts = callgrind(a.base if which == "base" else a.new, SCENES[name], warnock, out_dir)
            if cached:
                cached.parent.mkdir(parents=True, exist_ok=True)
                partial = cached.with_suffix(".tmp")
                partial.write_text(json.dumps(counts))
                partial.replace(cached)  # whole or absent for another run reading the cache
            return counts
        ir = dict(zip(runs, pool.map(run, runs)))
    print(f"base {a.base}\nnew  {a.new}\n257x257, --threads 1, default accel; Ir of the render alone "
          f"(between {RENDER_START} and {RENDER_END}) unless the row says whole run\n")
    rows, worst = [], 0.0
    for name in SCENES:
        for warnock in (False, True):
            (base_render, base_whole), (new_render, new_whole) = ir[(name, warnock, "base")], ir[(name, warnock, "new")]
            alone = base_render is not None and new_render is not None
            base_ir, new_ir = (base_render, new_render) if alone else (base_whole, new_whole)
            ratio = new_ir / base_ir
            worst = max(worst, ratio)
            rows.append([name, "warnock" if warnock else "pixel", "render" if alone else "whole run",
                         f"{base_ir:,}", f"{new_ir:,}", f"{ratio:.4f}"])
    table(["scene", "mode", "measured", "Ir base", "Ir new", "new/base"], rows)
    print(f"\nworst ratio {worst:.4f} (limit {a.limit}): {'over the limit' if worst > a.limit else 'within'}")
    return 1 if worst > a.limit else 0


if __name__ == "__main__":
    sys.exit(main())
