"""Shared by the benchmark scripts: run conetrace with --stats, read the JSON, take the best
of N timed runs, describe the machine, and hold tables that print as markdown and save as
JSON (what tools/bench/report.py assembles into BENCHMARKS.md). Benchmarks measure; they
never assert."""
import hashlib
import json
import os
import platform
import shlex
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SHARED = ROOT.parent / "shared"
BIN = Path(os.environ.get("CONETRACE_BIN", ROOT / "build" / "bin" / "conetrace"))
BUILD_BIN = ROOT / "build" / "bin"
SPD_SCENES = ["balls", "gears", "mount", "rings", "teapot", "tetra", "tree"]


def rerun_under_venv():
    """Runs this script again under the project's .venv/bin/python, where ./tools/test
    installs numpy, matplotlib and the conetrace package, unless this already is that Python
    (by sys.prefix, not the interpreter's path: a venv's python is a link to the system's).
    Returns only when it cannot: the caller then says what is missing."""
    venv = ROOT / ".venv"
    venv_python = venv / "bin" / "python"
    if venv_python.is_file() and Path(sys.prefix).resolve() != venv.resolve():
        os.execv(str(venv_python), [str(venv_python), *sys.argv])


def _first_field(path, key):
    try:
        for line in open(path):
            if line.startswith(key):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return None


def machine_facts():
    """CPU model, logical cores, memory and kernel, as a dict (the report's header)."""
    mem_kib = _first_field("/proc/meminfo", "MemTotal")
    mhz = _first_field("/proc/cpuinfo", "cpu MHz")
    return {"cpu": _first_field("/proc/cpuinfo", "model name") or platform.processor() or "?",
            "mhz": round(float(mhz)) if mhz else None,
            "cores": os.cpu_count(),
            "memory_gib": round(int(mem_kib.split()[0]) / 1024 / 1024, 1) if mem_kib else None,
            "kernel": f"{platform.system()} {platform.release()}",
            # Scheduling by session shares the cores between sessions, not threads (threads.py).
            "sched_autogroup": _first_line("/proc/sys/kernel/sched_autogroup_enabled") == "1"}


def _first_line(path):
    try:
        return Path(path).read_text().split("\n", 1)[0].strip()
    except OSError:
        return None


def machine():
    m = machine_facts()
    return f"{m['cpu']}, {m['cores']} cores, {m['memory_gib']:.0f} GiB, {m['kernel']}"


def load_average():
    """The 1-, 5- and 15-minute load averages (/proc/loadavg)."""
    try:
        return [float(v) for v in Path("/proc/loadavg").read_text().split()[:3]]
    except OSError:
        return None


def render(scene, *args, out_name="bench.exr", timeout=7200, binary=None):
    """Runs `conetrace render` (BIN, or `binary`) and returns its stats JSON."""
    with tempfile.TemporaryDirectory() as d:
        stats = Path(d) / "stats.json"
        cmd = [str(binary or BIN), "render", str(scene), "-o", str(Path(d) / out_name), "--stats", str(stats), "-q", *map(str, args)]
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
        if proc.returncode != 0:
            sys.exit(f"failed: {' '.join(cmd)}\n{proc.stderr}")
        return json.loads(stats.read_text())


def render_seconds(stats):
    return stats["time"]["render_s"]


def best_of(repeat, runs, seconds=render_seconds):
    """The fastest of `repeat` runs of each entry of `runs` (name -> function returning a
    stats JSON), by `seconds`. The entries take turns, round by round, so that a busy
    moment of the shared machine falls on all of them alike rather than on all the runs
    of one; the best run is the one least disturbed."""
    best = {}
    for _ in range(repeat):
        for name, run in runs.items():
            stats = run()
            if name not in best or seconds(stats) < seconds(best[name]):
                best[name] = stats
    return best


def best_render(repeat, scene, *args, binary=None):
    """The stats of the fastest of `repeat` renders of one scene and setting."""
    return best_of(repeat, {0: lambda: render(scene, *args, binary=binary)})[0]


def binary_hash(binary):
    """A short hash of a binary's bytes: the key of a cache of its renders or counts."""
    return hashlib.sha256(Path(binary).read_bytes()).hexdigest()[:16]


def per_cone(stats, key, kind="primary"):
    c = stats["counters"]["by_kind"].get(kind, {})
    return c.get(key, 0) / max(c.get("cones", 0), 1)


class Table:
    """A table of raw values, each column with a name and a format ("{:.3f}"; "" prints the
    value as it is). The values stay numbers in the JSON, so that the report computes its
    targets from them; the formats make the markdown."""

    def __init__(self, key, title, columns):
        self.key, self.title = key, title
        self.names = [name for name, _ in columns]
        self.formats = [fmt for _, fmt in columns]
        self.rows = []

    def add(self, *values):
        assert len(values) == len(self.names), (self.key, values)
        self.rows.append(list(values))

    def column(self, name):
        i = self.names.index(name)
        return [r[i] for r in self.rows]

    def as_json(self):
        return {"key": self.key, "title": self.title, "columns": self.names, "formats": self.formats, "rows": self.rows}

    @classmethod
    def from_json(cls, j):
        t = cls(j["key"], j["title"], list(zip(j["columns"], j["formats"])))
        t.rows = j["rows"]
        return t

    def markdown(self):
        cells = [[cell(v, f) for v, f in zip(r, self.formats)] for r in self.rows]
        lines = ["| " + " | ".join(self.names) + " |", "|" + "|".join("---" for _ in self.names) + "|"]
        return "\n".join(lines + ["| " + " | ".join(r) + " |" for r in cells])


def table(header, rows):
    """Prints rows of ready-made cells as a markdown table, columns aligned for a terminal."""
    widths = [max(len(str(h)), *(len(str(r[i])) for r in rows)) for i, h in enumerate(header)]
    line = lambda cells: "| " + " | ".join(str(c).rjust(w) for c, w in zip(cells, widths)) + " |"
    print(line(header))
    print("|" + "|".join("-" * (w + 2) for w in widths) + "|")
    for r in rows:
        print(line(r))
    sys.stdout.flush()


def cell(value, fmt):
    if value is None:
        return "-"
    return fmt.format(value) if fmt else str(value)


def add_json_option(parser):
    parser.add_argument("--json", type=Path, metavar="FILE",
                        help="also write the tables, the command and the settings as JSON (for report.py)")


def emit(args, tables, **facts):
    """Prints each table as markdown and, with --json FILE, writes the tables, the command
    that made them and `facts` (settings, the machine) to FILE."""
    for t in tables:
        print(f"{t.title}\n\n{t.markdown()}\n", flush=True)
    if args.json:
        script = str(Path(sys.argv[0]).resolve().relative_to(ROOT))
        command = "python3 " + shlex.join([script, *strip_json_option(sys.argv[1:])])
        doc = {"command": command, "machine": machine_facts(), **facts, "tables": [t.as_json() for t in tables]}
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(doc, indent=1) + "\n")


def strip_json_option(argv):
    out, skip = [], False
    for a in argv:
        if skip:
            skip = False
        elif a == "--json":
            skip = True
        elif not a.startswith("--json="):
            out.append(a)
    return out
