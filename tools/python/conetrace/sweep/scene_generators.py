"""Scenes a spec makes with a program (docs/sweeps.md, "Generated scenes"): a scene entry
`{generate: [PROGRAM, ARG...], format: nff}` whose arguments hold `{name}` fields, each
the value of an axis `G.name` (and `{out}`, the file to write; without it the program's
standard output is the scene).

A generated scene's key is a hash of the program file's bytes and its arguments with the
values in, so that planning a sweep (its keys, `status`) runs nothing; `run` makes the
scenes its jobs need that are not made yet, into DB.scenes/, before any job starts.
"""
import hashlib
import json
import os
import re
import subprocess

GENERATOR_PREFIX = "G."
FORMATS = ("json", "nff", "obj", "ply", "off")
_FIELD = re.compile(r"\{([^{}]*)\}")
GENERATE_TIMEOUT_S = 3600


class Generator:
    """A scene entry that generates: its program (absolute), its argument patterns and the
    file format it writes."""

    def __init__(self, program, args, fmt, label):
        self.program = program
        self.args = args
        self.format = fmt
        self.label = label  # as the spec writes it, for messages and the table's scene column

    def fields(self):
        return {f for a in self.args for f in _FIELD.findall(a)} - {"out"}

    def argv(self, values, out):
        """The command line with the values of the G. axes in ({name}) and `out`."""
        def fill(text):
            return _FIELD.sub(lambda m: out if m.group(1) == "out" else _text(values[m.group(1)]), text)
        return [self.program] + [fill(a) for a in self.args]

    def key(self, values):
        h = hashlib.sha256()
        with open(self.program, "rb") as f:
            h.update(f.read())
        h.update(json.dumps([self.argv(values, "{out}"), self.format]).encode())
        return h.hexdigest()[:20]

    def scene_path(self, folder, values):
        return os.path.join(folder, f"{self.key(values)}.{self.format}")

    def label_for(self, values):
        """What the table's scene column says: the command as the spec writes it, filled."""
        return " ".join([self.label] + [a for a in self.argv(values, "{out}")[1:]])


def _text(value):
    return json.dumps(value) if not isinstance(value, str) else value


def make(generator, values, folder):
    """Runs the generator unless its scene is made already; its path. RuntimeError with
    the program's own message when it fails."""
    path = generator.scene_path(folder, values)
    if os.path.exists(path):
        return path
    os.makedirs(folder, exist_ok=True)
    tmp = f"{path}.{os.getpid()}.tmp.{generator.format}"
    try:
        argv = generator.argv(values, tmp)
        writes_out = any("{out}" in a for a in generator.args)
        with open(tmp if not writes_out else os.devnull, "wb") as stdout:
            r = subprocess.run(argv, stdout=stdout, stderr=subprocess.PIPE, timeout=GENERATE_TIMEOUT_S)
        if r.returncode != 0:
            message = r.stderr.decode(errors="replace").strip().splitlines()
            raise RuntimeError(f"{' '.join(argv)}: exit status {r.returncode}"
                               + (f": {message[-1]}" if message else ""))
        os.replace(tmp, path)
        return path
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
