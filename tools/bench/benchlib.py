"""Shared by the benchmark scripts: run conetrace with --stats, read the JSON, describe
the machine, print markdown tables. Benchmarks measure; they never assert."""
import hashlib
import json
import os
import platform
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SHARED = ROOT.parent / "shared"
BIN = Path(os.environ.get("CONETRACE_BIN", ROOT / "build" / "bin" / "conetrace"))


def machine():
    cpu = platform.processor() or "?"
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    mem = "?"
    try:
        for line in open("/proc/meminfo"):
            if line.startswith("MemTotal"):
                mem = f"{int(line.split()[1]) / 1024 / 1024:.0f} GiB"
    except OSError:
        pass
    return f"{cpu}, {os.cpu_count()} cores, {mem}, {platform.system()} {platform.release()}"


def render(scene, *args, out_name="bench.exr", timeout=7200, binary=None):
    """Runs `conetrace render` (BIN, or `binary`) and returns its stats JSON."""
    with tempfile.TemporaryDirectory() as d:
        stats = Path(d) / "stats.json"
        cmd = [str(binary or BIN), "render", str(scene), "-o", str(Path(d) / out_name), "--stats", str(stats), "-q", *map(str, args)]
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
        if proc.returncode != 0:
            sys.exit(f"failed: {' '.join(cmd)}\n{proc.stderr}")
        return json.loads(stats.read_text())


def binary_hash(binary):
    """A short hash of a binary's bytes: the key of a cache of its renders or counts."""
    return hashlib.sha256(Path(binary).read_bytes()).hexdigest()[:16]


def table(header, rows):
    widths = [max(len(str(h)), *(len(str(r[i])) for r in rows)) for i, h in enumerate(header)]
    line = lambda cells: "| " + " | ".join(str(c).rjust(w) for c, w in zip(cells, widths)) + " |"
    print(line(header))
    print("|" + "|".join("-" * (w + 2) for w in widths) + "|")
    for r in rows:
        print(line(r))
    sys.stdout.flush()


def per_cone(stats, key, kind="primary"):
    c = stats["counters"]["by_kind"].get(kind, {})
    return c.get(key, 0) / max(c.get("cones", 0), 1)
