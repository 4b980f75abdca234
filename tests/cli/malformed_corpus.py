#!/usr/bin/env python3
"""The malformed corpus: bad inputs made from the tree's real scenes.

From scenes/*.json, a few of ../shared/spd/*.nff and the meshes of tests/data, it makes:
  truncated   the file cut at the end of every line, and in the middle of every line
  nonfinite   nan, inf, -inf and 1e999 in every numeric field (text and binary PLY)
  huge        1e300 and -1e300 in every numeric field (loaded or rejected, never a crash)
  sizes       huge, zero and negative sizes and counts (resolution, vertex and face counts)
  types       wrong JSON types in every field; words and fractions where NFF wants numbers
  nesting     JSON nested 100,000 deep, at the top and inside a field
  garbage     random bytes, random bytes inside a real file, NUL bytes, bad UTF-8
  bom         a UTF-8 byte-order mark (and UTF-16's) before a real file

Each case expects either "error" (exit 2, a message naming FILE:LINE, no output file) or
"any" (that, or exit 0 with its image written: a cut at a line end can leave a valid NFF).
Nothing may crash, hang or exit 1. tests/cli/test_malformed_corpus.py runs it against the
CLI; `malformed_corpus.py DIR` writes the cases into DIR to look at them.
"""
import json
import random
import re
import struct
import sys
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SHARED = ROOT.parent / "shared"

# Small enough that every line can be cut and every number replaced.
JSON_SOURCES = ["scenes/six_spheres.json", "scenes/examples/minimal.json", "scenes/examples/all_shapes.json"]
NFF_SOURCES = ["balls-1.nff", "balls-2.nff"]
NFF_HEADS = ["teapot.nff", "rings.nff", "gears.nff"]  # the first 40 lines: polygons, pp, cylinders
MESH_SOURCES = ["tests/data/cube.obj", "tests/data/quad.ply", "tests/data/tetra.off", "scenes/examples/pyramid.off"]
BINARY_PLY = "tests/data/triangle_binary.ply"


@dataclass
class Case:
    name: str       # unique, also the file's stem
    category: str
    suffix: str     # .json, .nff, .obj, .ply, .off
    data: bytes
    expect: str     # "error" or "any"
    keep_resolution: bool = False  # render at the file's own resolution (sizes), not --res 8x8

    @property
    def filename(self):
        return self.name + self.suffix


NUMBER = re.compile(rb"(?<![\w.$+-])[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?(?![\w.])")
JSON_STRING_OR_NUMBER = re.compile(rb'"(?:[^"\\]|\\.)*"|' + NUMBER.pattern)


def numeric_spans(data, suffix):
    """(start, end) of every number outside comments (and, in JSON, outside strings)."""
    spans = []
    if suffix == ".json":
        for m in JSON_STRING_OR_NUMBER.finditer(data):
            if not m.group().startswith(b'"'):
                spans.append(m.span())
        return spans
    offset = 0
    for line in data.splitlines(keepends=True):
        body = line.split(b"#", 1)[0]
        if suffix == ".ply" and (body.startswith(b"comment") or body.startswith(b"obj_info")):
            body = b""
        for m in NUMBER.finditer(body):
            spans.append((offset + m.start(), offset + m.end()))
        offset += len(line)
    return spans


def replace_each_number(base, stem, category, suffix, data, values, expect):
    out = []
    for i, (a, b) in enumerate(numeric_spans(data, suffix)):
        for j, v in enumerate(values):
            out.append(Case(f"{stem}-{category}-n{i}-{j}", category, suffix, data[:a] + v + data[b:], expect))
    return out


def truncations(stem, suffix, data):
    out = []
    lines = data.splitlines(keepends=True)
    json_like = suffix == ".json"
    for i in range(len(lines)):
        prefix = b"".join(lines[:i])
        # A cut JSON document is never valid; a cut NFF or OBJ can be a smaller valid scene.
        out.append(Case(f"{stem}-truncated-l{i}", "truncated", suffix, prefix, "error" if json_like else "any"))
        half = lines[i][: max(1, len(lines[i].rstrip(b"\r\n")) // 2)]
        out.append(Case(f"{stem}-truncated-m{i}", "truncated", suffix, prefix + half, "error" if json_like else "any"))
    return out


def json_paths(value, path=()):
    """Every (path, value) of a parsed JSON document, containers included."""
    yield path, value
    if isinstance(value, dict):
        for k, v in value.items():
            yield from json_paths(v, path + (k,))
    elif isinstance(value, list):
        for i, v in enumerate(value):
            yield from json_paths(v, path + (i,))


def with_value(doc, path, new):
    doc = json.loads(json.dumps(doc))
    target = doc
    for k in path[:-1]:
        target = target[k]
    target[path[-1]] = new
    return doc


def wrong_types(value):
    if isinstance(value, bool):
        return ["yes", 1]
    if isinstance(value, (int, float)):
        return ["one", None, [value], {}]
    if isinstance(value, str):
        return [1, None]
    if isinstance(value, list):
        return ["list", 1, {}]
    if isinstance(value, dict):
        return [[], 1]
    return [1]


def json_cases(stem, data):
    doc = json.loads(data)
    out = []
    for i, (path, value) in enumerate(json_paths(doc)):
        if not path or path == ("$schema",):
            continue  # the document itself; "$schema" is only an editor's hint
        for j, wrong in enumerate(wrong_types(value)):
            text = json.dumps(with_value(doc, path, wrong), indent=2).encode()
            out.append(Case(f"{stem}-types-p{i}-{j}", "types", ".json", text, "error"))
    deep = 100_000
    out.append(Case(f"{stem}-nesting-top", "nesting", ".json", b"[" * deep + b"]" * deep, "error"))
    inner = data.replace(b'"shapes": [', b'"shapes": [' + b"[" * deep + b"]" * deep + b",", 1)
    out.append(Case(f"{stem}-nesting-shapes", "nesting", ".json", inner, "error"))
    objects = b'{"a": ' * deep + b"1" + b"}" * deep
    out.append(Case(f"{stem}-nesting-param", "nesting", ".json",
                    data.replace(b'"conetrace_scene": 1,', b'"conetrace_scene": 1, "params": ' + objects + b",", 1),
                    "error"))
    # Sizes: the resolution and radii, huge, zero and negative.
    for k, res in enumerate([[0, 4], [-4, 4], [4, -1], [99999999, 99999999], [4294967296, 4], [2147483648, 2]]):
        d = json.loads(json.dumps(doc))
        d.setdefault("camera", {})["resolution"] = res
        d.get("params", {}).pop("resolution", None)
        out.append(Case(f"{stem}-sizes-res{k}", "sizes", ".json", json.dumps(d, indent=2).encode(), "error",
                        keep_resolution=True))
    return out


def nff_cases(stem, data):
    out = []
    lines = data.splitlines(keepends=True)
    words = [b"zero", b"1..2", b"0x10", b"1,5"]
    for i, line in enumerate(lines):
        fields = line.split()
        if not fields:
            continue
        head = fields[0]
        if head == b"resolution":
            for k, v in enumerate([b"0 4", b"-4 4", b"4 -1", b"99999999 99999999", b"4.5 4", b"2147483648 2"]):
                text = b"".join(lines[:i]) + b"resolution " + v + b"\n" + b"".join(lines[i + 1:])
                out.append(Case(f"{stem}-sizes-l{i}-{k}", "sizes", ".nff", text, "error", keep_resolution=True))
        if head in (b"p", b"pp") and len(fields) == 2:
            for k, v in enumerate([b"0", b"2", b"-3", b"999999999", b"2147483648", b"3.5"]):
                text = b"".join(lines[:i]) + head + b" " + v + b"\n" + b"".join(lines[i + 1:])
                out.append(Case(f"{stem}-sizes-l{i}-{k}", "sizes", ".nff", text, "error"))
        # A word where a number belongs (the first numeric field of each line).
        m = NUMBER.search(line)
        if m and head not in (b"#",):
            for k, w in enumerate(words):
                text = b"".join(lines[:i]) + line[:m.start()] + w + line[m.end():] + b"".join(lines[i + 1:])
                out.append(Case(f"{stem}-types-l{i}-{k}", "types", ".nff", text, "error"))
    return out


def mesh_size_cases(stem, suffix, data):
    out = []
    lines = data.splitlines(keepends=True)

    def swap(i, new, k, category="sizes"):
        text = b"".join(lines[:i]) + new + b"".join(lines[i + 1:])
        out.append(Case(f"{stem}-{category}-l{i}-{k}", category, suffix, text, "error"))

    if suffix == ".off":
        header = next(i for i, l in enumerate(lines) if l.split() and not l.startswith(b"#") and l.strip() != b"OFF")
        nv, nf = lines[header].split()[:2]
        for k, (a, b) in enumerate([(b"-1", nf), (nv, b"-1"), (b"999999999", nf), (nv, b"999999999"),
                                    (b"4294967296", nf), (b"2.5", nf)]):
            swap(header, a + b" " + b + b" 0\n", k)
        face = len(lines) - 1
        for k, n in enumerate([b"-3", b"999999999", b"0", b"2"]):
            swap(face, n + b" " + b" ".join(lines[face].split()[1:]) + b"\n", 10 + k)
    elif suffix == ".ply":
        for i, l in enumerate(lines):
            if l.startswith(b"element "):
                name = l.split()[1]
                for k, n in enumerate([b"-1", b"999999999", b"4294967296", b"1.5"]):
                    swap(i, b"element " + name + b" " + n + b"\n", k)
        face = len(lines) - 1
        for k, n in enumerate([b"255", b"2", b"-1"]):
            swap(face, n + b" " + b" ".join(lines[face].split()[1:]) + b"\n", 10 + k)
    elif suffix == ".obj":
        for i, l in enumerate(lines):
            if l.startswith(b"f "):
                for k, f in enumerate([b"f 1 2 999999999\n", b"f 0 1 2\n", b"f 1 2 -999\n", b"f 1 2\n", b"f 1 2 x\n"]):
                    swap(i, f, k)
                break
    return out


def binary_ply_cases(stem, data):
    """nan and inf in each float of a binary little-endian PLY's vertices."""
    out = []
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode("ascii").splitlines()
    if "format binary_little_endian 1.0" not in header:
        return out
    nv = next(int(l.split()[2]) for l in header if l.startswith("element vertex"))
    props = []
    in_vertex = False
    for l in header:
        if l.startswith("element"):
            in_vertex = l.startswith("element vertex")
        elif l.startswith("property") and in_vertex:
            props.append(l.split()[1])
    if any(p != "float" for p in props):
        return out
    for i in range(nv * len(props)):
        for j, v in enumerate([float("nan"), float("inf"), -float("inf")]):
            at = end + 4 * i
            out.append(Case(f"{stem}-nonfinite-f{i}-{j}", "nonfinite", ".ply",
                            data[:at] + struct.pack("<f", v) + data[at + 4:], "error"))
    out.append(Case(f"{stem}-truncated-body", "truncated", ".ply", data[:end + 5], "error"))
    return out


def garbage_cases(sources):
    out = []
    rng = random.Random(13)
    for suffix in (".json", ".nff", ".obj", ".ply", ".off"):
        for k in range(3):
            blob = bytes(rng.randrange(256) for _ in range(rng.choice([1, 64, 4096])))
            out.append(Case(f"random{k}-garbage{suffix.replace('.', '-')}", "garbage", suffix, blob, "error"))
    for stem, suffix, data in sources:
        lines = data.splitlines(keepends=True)
        at = len(lines) // 2
        blob = bytes(rng.randrange(128, 256) for _ in range(64)) + b"\n"
        mid = b"".join(lines[:at])
        out.append(Case(f"{stem}-garbage-inside", "garbage", suffix, mid + blob + b"".join(lines[at:]), "error"))
        out.append(Case(f"{stem}-garbage-nul", "garbage", suffix, mid + b"\0" + b"".join(lines[at:]), "error"))
        out.append(Case(f"{stem}-garbage-utf8", "garbage", suffix, mid + b"\xc3\x28 \xff\xfe\n" + b"".join(lines[at:]),
                        "error"))
    return out


def bom_cases(sources):
    out = []
    for stem, suffix, data in sources:
        # A UTF-8 mark may be skipped or refused (at line 1); UTF-16 text is not ours.
        out.append(Case(f"{stem}-bom-utf8", "bom", suffix, b"\xef\xbb\xbf" + data, "any"))
        utf16 = b"\xff\xfe" + data.decode("latin-1").encode("utf-16-le")
        out.append(Case(f"{stem}-bom-utf16", "bom", suffix, utf16, "error"))
    return out


def sources():
    """(stem, suffix, bytes) of every real input the corpus starts from."""
    out = []
    for rel in JSON_SOURCES:
        p = ROOT / rel
        out.append((p.stem, ".json", p.read_bytes()))
    for name in NFF_SOURCES:
        p = SHARED / "spd" / name
        out.append((p.stem, ".nff", p.read_bytes()))
    for name in NFF_HEADS:
        p = SHARED / "spd" / name
        lines = p.read_bytes().splitlines(keepends=True)
        head = lines[:40]
        # Cut after a whole entity: drop the trailing lines of an unfinished polygon.
        while head and not re.match(rb"^(s|f|l|b|v|from|at|up|angle|hither|resolution) ", head[-1] + b" "):
            head.pop()
        out.append((p.stem + "-head", ".nff", b"".join(head)))
    for rel in MESH_SOURCES:
        p = ROOT / rel
        out.append((p.stem + "-" + p.suffix[1:], p.suffix, p.read_bytes()))
    return out


def generate():
    cases = []
    srcs = sources()
    for stem, suffix, data in srcs:
        cases += truncations(stem, suffix, data)
        cases += replace_each_number(ROOT, stem, "nonfinite", suffix, data, [b"nan", b"inf", b"-inf", b"1e999"], "error")
        cases += replace_each_number(ROOT, stem, "huge", suffix, data, [b"1e300", b"-1e300"], "any")
        if suffix == ".json":
            cases += json_cases(stem, data)
        elif suffix == ".nff":
            cases += nff_cases(stem, data)
        else:
            cases += mesh_size_cases(stem, suffix, data)
    ply = ROOT / BINARY_PLY
    cases += binary_ply_cases(ply.stem, ply.read_bytes())
    cases += garbage_cases(srcs)
    cases += bom_cases(srcs)
    names = [c.name for c in cases]
    assert len(names) == len(set(names)), "case names must be unique"
    return cases


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = Path(sys.argv[1])
    out.mkdir(parents=True, exist_ok=True)
    cases = generate()
    for c in cases:
        (out / c.filename).write_bytes(c.data)
    counts = {}
    for c in cases:
        counts[c.category] = counts.get(c.category, 0) + 1
    print(f"{len(cases)} cases in {out}: " + ", ".join(f"{k} {v}" for k, v in sorted(counts.items())))


if __name__ == "__main__":
    main()
