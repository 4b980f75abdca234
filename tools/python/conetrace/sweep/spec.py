"""A sweep spec (docs/sweeps.md): read, checked in full before any job runs, every error at the
spec's file:line:col, and expanded into its jobs.

Option names and their checks come from conetrace.OPTIONS (the renderer's one option
table), so a new render option is a sweep axis with no change here.
"""
import difflib
import itertools
import json
import os
import re

import conetrace

from .scene_generators import FORMATS, GENERATOR_PREFIX, Generator
from .spec_source import Located, SpecError, read_spec_text

TOP_KEYS = ("scenes", "options", "axes", "repeats", "reference", "images", "time_limit", "frames")
FRAME_KEYS = ("orbit", "keyframes", "count", "chunk")
ORBIT_KEYS = ("center", "radius", "height", "start_deg", "turns", "fov_deg")
DEFAULT_CHUNK = 8  # frames a worker renders in one task: the accelerator's build and the
# task's round trip shared by 8, and 64 frames still spread over 8 workers
DEFINE_PREFIX = "D."
_RENDER = {o["name"]: o for o in conetrace.OPTIONS if o["scope"] == "render"}
_LOAD = {o["name"]: o for o in conetrace.OPTIONS if o["scope"] == "load"}
_CLI_ONLY = {o["name"] for o in conetrace.OPTIONS if o["scope"] == "cli"}
_FIELD = re.compile(r"\{([^{}]*)\}")


class Setting:
    """One name a spec can set: a render option, a load option or a -D define."""

    def __init__(self, name, option=None):
        self.name = name  # as written in the spec's canonical form: "footprint", "D.resolution", "G.depth"
        self.option = option  # the OPTIONS entry, None for a define or a generator's value

    @property
    def is_define(self):
        return self.option is None and self.name.startswith(DEFINE_PREFIX)

    @property
    def is_generator_value(self):
        return self.name.startswith(GENERATOR_PREFIX)


class Spec:
    """A checked spec: see docs/sweeps.md for its fields."""

    def __init__(self, path, scenes, fixed, axes, repeats, reference, images, time_limit, frames=None, groups=None):
        self.path = path  # absolute
        self.scenes = scenes  # [(as written, absolute path)]
        self.fixed = fixed  # {name: value}, the options and defines of every job
        self.axes = axes  # [(name, [values])], in the spec's order (of every group, their values merged)
        # [[(name, [values])]]: the jobs are each group's product in turn (axes written as a
        # list of mappings); one group, the axes, when written as one mapping
        self.groups = groups if groups is not None else [axes]
        self.repeats = repeats
        self.reference = reference  # {name: value} or None
        self.images = images  # path pattern (absolute) or None
        self.time_limit = time_limit  # seconds or None (a frame's, with frames)
        self.frames = frames  # FramesSpec or None

    @property
    def folder(self):
        return os.path.dirname(self.path)

    def combinations(self):
        """Every (scene as written, scene path, {name: value} of the axes, repeat index), in
        the order the jobs run: scenes, then each group of axes in turn, its axes as nested
        loops, then repeats."""
        for label, scene in self.scenes:
            for group in self.groups:
                names = [n for n, _ in group]
                for values in itertools.product(*[v for _, v in group]):
                    for repeat in range(self.repeats):
                        yield label, scene, dict(zip(names, values)), repeat


class FramesSpec:
    """A camera path: every combination of the other axes renders its frames, one job (and
    row) per frame, `chunk` frames at a time in one worker (conetrace.batch)."""

    def __init__(self, cameras, chunk, described):
        self.cameras = cameras  # [{from, at, up[, fov_deg]}], one per frame
        self.chunk = chunk
        self.described = described  # the spec's entry as plain values (part of every frame's key)


def _frames(node):
    from .. import batch

    m = _mapping(node, "'frames'")
    for k in m:
        if k not in FRAME_KEYS:
            close = difflib.get_close_matches(k, FRAME_KEYS, n=1)
            hint = f" (did you mean '{close[0]}'?)" if close else ""
            raise node.key(k).error(f"unknown key '{k}'{hint}: 'frames' has {', '.join(FRAME_KEYS)}")
    paths = [k for k in ("orbit", "keyframes") if k in m]
    if len(paths) != 1:
        raise node.error("'frames' needs one camera path: orbit {center, radius, height} or keyframes [...]")
    if "count" not in m:
        raise node.error("'frames' needs count, the number of frames")
    count = _number(m["count"], "'count' (frames)", integer=True)
    chunk = _number(m["chunk"], "'chunk' (frames per task)", integer=True) if "chunk" in m else DEFAULT_CHUNK
    if "orbit" in m:
        o = _mapping(m["orbit"], "'orbit'")
        for k in o:
            if k not in ORBIT_KEYS:
                raise m["orbit"].key(k).error(f"unknown key '{k}': an orbit has {', '.join(ORBIT_KEYS)}")
        for k in ("center", "radius", "height"):
            if k not in o:
                raise m["orbit"].error(f"the orbit needs {k} (it has center, radius, height, and optionally "
                                       "start_deg, turns, fov_deg)")
        for k in ("radius", "height", "start_deg", "turns", "fov_deg"):
            if k in o and (isinstance(o[k].value, bool) or not isinstance(o[k].value, (int, float))):
                raise o[k].error(f"the orbit's {k} must be a number, not {o[k].value!r}")
        plain = {k: v.plain() for k, v in o.items()}
        try:
            cameras = batch.orbit(plain.pop("center"), plain.pop("radius"), plain.pop("height"), count, **plain)
        except ValueError as e:
            raise m["orbit"].error(str(e)) from None
    else:
        if not isinstance(m["keyframes"].value, list):
            raise m["keyframes"].error("'keyframes' is a list of {from, at[, up, fov_deg]}")
        try:
            cameras = batch.keyframes(m["keyframes"].plain(), count)
        except ValueError as e:
            raise m["keyframes"].error(str(e)) from None
    return FramesSpec(cameras, chunk, node.plain())


def setting_of(name_node):
    """The Setting a key of `options`, `axes` or `reference` names (a Located str), or a
    SpecError at it with a did-you-mean."""
    name = name_node.value
    if name.startswith(GENERATOR_PREFIX):
        if not name[len(GENERATOR_PREFIX):]:
            raise name_node.error("'G.' needs the name of a generator's field, as G.depth")
        return Setting(name)
    if name.startswith(DEFINE_PREFIX):
        define = name[len(DEFINE_PREFIX):]
        if not define:
            raise name_node.error("'D.' needs the name of a scene param, as D.resolution")
        return Setting(name)
    canon = name.replace("-", "_")
    if canon in _RENDER:
        return Setting(canon, _RENDER[canon])
    if canon in _LOAD:
        return Setting(canon, _LOAD[canon])
    if canon in _CLI_ONLY:
        raise name_node.error(f"'{name}' is an option of the CLI only, not of a render (a sweep records "
                              "stats and writes images itself: see 'images')")
    known = list(_RENDER) + list(_LOAD)
    close = difflib.get_close_matches(canon, known, n=1)
    hint = f" (did you mean '{close[0]}'?)" if close else ""
    raise name_node.error(f"unknown option '{name}'{hint}; a scene param is written D.NAME, a generator's "
                          "field G.NAME")


def check_value(setting, node):
    """The value `node` holds for `setting`, checked against its OPTIONS entry (type,
    choices, range); a define takes any JSON value."""
    v = node.value
    if setting.option is None:  # a define or a generator's value: any JSON value
        return node.plain()
    o = setting.option
    kind, name = o["type"], setting.name
    if kind == "flag":
        if not isinstance(v, bool):
            raise node.error(f"{name} is a flag: true or false, not {v!r}")
        return v
    if kind == "int":
        if isinstance(v, bool) or not isinstance(v, int):
            raise node.error(f"{name} takes an integer, not {v!r}")
    elif kind == "float":
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise node.error(f"{name} takes a number, not {v!r}")
        v = float(v)
    elif kind == "choice":
        if v not in o["choices"]:
            close = difflib.get_close_matches(str(v), o["choices"], n=1)
            hint = f" (did you mean '{close[0]}'?)" if close else ""
            raise node.error(f"{name} takes one of {', '.join(o['choices'])}, not {v!r}{hint}")
        return v
    elif kind == "str":
        if not isinstance(v, str):
            raise node.error(f"{name} takes a string, not {v!r}")
        if name == "res" and v and not re.fullmatch(r"[1-9][0-9]*x[1-9][0-9]*", v):
            raise node.error(f"res takes WIDTHxHEIGHT, as 64x64, not {v!r}")
        return v
    elif kind == "list":
        if not isinstance(v, list) or not all(isinstance(x.value, str) for x in v):
            raise node.error(f"{name} takes a list of strings")
        return node.plain()
    if "min" in o and not (o["min"] <= v <= o["max"]):
        raise node.error(f"{name} must be in [{o['min']}, {o['max']}], not {v!r}")
    return v


def _mapping(node, what):
    if not isinstance(node.value, dict):
        raise node.error(f"{what} must be a mapping (name: value)")
    return node.value


def _number(node, what, integer=False, positive=True):
    v = node.value
    ok = isinstance(v, int) if integer else isinstance(v, (int, float))
    if isinstance(v, bool) or not ok or (positive and v <= 0):
        kind = "a positive integer" if integer else "a positive number"
        raise node.error(f"{what} must be {kind}, not {v!r}")
    return v


def _range_values(setting, node):
    """{from, to, step} (to included, step added) or {from, to, factor} (multiplied)."""
    r = node.value
    for k in r:
        if k not in ("from", "to", "step", "factor"):
            raise node.key(k).error(f"a range has from, to and step or factor, not '{k}'")
    for k in ("from", "to"):
        if k not in r:
            raise node.error(f"a range needs '{k}'")
    if ("step" in r) == ("factor" in r):
        raise node.error("a range needs one of 'step' (added) or 'factor' (multiplied)")
    lo, hi = (_number(r[k], f"range '{k}'", positive=False) for k in ("from", "to"))
    if "step" in r:
        step = _number(r["step"], "a range's step")
        count = int((hi - lo) / step + 1e-9) + 1 if hi >= lo else 0
        raw = [lo + i * step for i in range(count)]
    else:
        factor = _number(r["factor"], "a range's factor")
        if factor <= 1 or lo <= 0:
            raise node.error("a range with a factor needs factor > 1 and from > 0")
        raw, x = [], lo
        while x <= hi * (1 + 1e-12):
            raw.append(x)
            x *= factor
    if not raw:
        raise node.error(f"the range from {lo} to {hi} is empty")
    integer = setting.option is not None and setting.option["type"] == "int"
    values = []
    for x in raw:
        x = int(round(x)) if integer or all(isinstance(r[k].value, int) for k in r) else x
        values.append(check_value(setting, Located(x, node.where)))
    return values


def _axis_values(setting, node):
    if isinstance(node.value, list):
        if not node.value:
            raise node.error(f"the axis {setting.name} has no values")
        return [check_value(setting, n) for n in node.value]
    if isinstance(node.value, dict):
        return _range_values(setting, node)
    raise node.error(f"the axis {setting.name} takes a list of values or a range {{from, to, step}}")


def _scene_params(path):
    """The params a .json scene declares (None for a format without params)."""
    if not path.lower().endswith(".json"):
        return None
    try:
        with open(path, encoding="utf-8") as f:
            params = json.load(f).get("params", {})
        return set(params) if isinstance(params, dict) else set()
    except (ValueError, AttributeError):
        return set()  # the loader names the error when a job loads it


def _check_defines(names, scenes):
    """Every D.name node is a param of every scene (a scene without it would fail every job)."""
    for node in names:
        param = node.value[len(DEFINE_PREFIX):]
        for label, path in scenes:
            if isinstance(path, Generator):
                if path.format != "json":
                    raise node.error(f"the generated scene {label} is .{path.format}, which has no params, so "
                                     f"{node.value} does not apply to it")
                continue  # its params are known once it is made: the loader checks them
            params = _scene_params(path)
            if params is None:
                raise node.error(f"the scene {label} has no params (only .json scenes do), so {node.value} "
                                 "does not apply to it")
            if param not in params:
                declared = ", ".join(sorted(params)) or "none"
                raise node.error(f"the scene {label} declares no param '{param}' (it declares: {declared})")


def _generator(n, folder):
    entry = n.value
    for k in entry:
        if k not in ("generate", "format"):
            raise n.key(k).error(f"a generated scene has 'generate' and 'format', not '{k}'")
    if "generate" not in entry or "format" not in entry:
        raise n.error("a generated scene needs 'generate' (the program and its arguments) and 'format' (nff, json, "
                      "...); a plain scene is a path")
    g, fmt = entry["generate"], entry["format"]
    args = g.value if isinstance(g.value, list) else None
    if not args or not all(isinstance(a.value, (str, int, float)) and not isinstance(a.value, bool) for a in args):
        raise g.error("'generate' is a list: the program (relative to the spec) and its arguments, "
                      "as [../../tools/sphereflake, '{depth}']")
    if fmt.value not in FORMATS:
        raise fmt.error(f"the format is one of {', '.join(FORMATS)}, not {fmt.value!r}")
    program = os.path.normpath(os.path.join(folder, args[0].value))
    if not os.path.isfile(program):
        raise args[0].error(f"no program {args[0].value} (looked for {program})")
    if not os.access(program, os.X_OK):
        raise args[0].error(f"{args[0].value} is not executable")
    return Generator(program, [str(a.value) for a in args[1:]], fmt.value, args[0].value)


def _scenes(node, folder):
    items = node.value if isinstance(node.value, list) else [node]
    if not items:
        raise node.error("'scenes' lists no scene")
    out = []
    for n in items:
        if isinstance(n.value, dict):
            generator = _generator(n, folder)
            out.append((generator.label, generator, n))
            continue
        if not isinstance(n.value, str):
            raise n.error("a scene is a path (relative to the spec's folder) or {generate: [...], format: ...}")
        path = os.path.normpath(os.path.join(folder, n.value))
        if not os.path.isfile(path):
            raise n.error(f"no scene file {n.value} (looked for {path})")
        out.append((n.value, path, n))
    return out


def _check_generators(scenes, settings):
    """Every {field} of a generator is a G. setting, and every G. setting is some
    generator's field. `settings`: {name: key node} of options and axes."""
    given = {n[len(GENERATOR_PREFIX):]: node for n, node in settings.items() if n.startswith(GENERATOR_PREFIX)}
    used = set()
    for label, path, node in scenes:
        if isinstance(path, Generator):
            for field in sorted(path.fields()):
                if field not in given:
                    raise node.error(f"the generator {label} takes {{{field}}}: give G.{field} in 'axes' or "
                                     "'options'")
            used |= path.fields()
    for name, node in given.items():
        if name not in used:
            raise node.error(f"G.{name} is a field of no generated scene")


def _image_pattern(node, folder, varying, axis_names):
    """The images' path pattern; `varying`: the fields that differ between jobs (the axes
    of two values or more, scene and repeat where there are several)."""
    if not isinstance(node.value, str) or not node.value:
        raise node.error("'images' is a path pattern, as images/{scene}_{footprint}.png")
    ext = os.path.splitext(node.value)[1].lower()
    if ext not in (".exr", ".png"):
        raise node.error("the images must end in .exr or .png")
    fields = []
    allowed = {"scene", "repeat", "key", "index"} | set(axis_names)
    for written in _FIELD.findall(node.value):
        field, _, fmt = written.partition(":")
        fields.append(field)
        if fmt and field not in ("frame", "index", "repeat"):
            raise node.error(f"the pattern's field {{{written}}}: only frame, index and repeat take a format")
        if fmt:
            try:
                format(0, fmt)
            except ValueError as e:
                raise node.error(f"the pattern's field {{{written}}}: {e}") from None
        if field not in allowed:
            close = difflib.get_close_matches(field, sorted(allowed), n=1)
            hint = f" (did you mean '{close[0]}'?)" if close else ""
            raise node.error(f"the pattern's field {{{field}}} is not one of {', '.join(sorted(allowed))}{hint}")
    missing = [f for f in varying if f not in fields]
    if "key" not in fields and "index" not in fields and missing:
        raise node.error("two jobs would write one image: the pattern needs {key} or "
                         + ", ".join(f"{{{f}}}" for f in missing))
    return os.path.normpath(os.path.join(folder, node.value))


def parse_spec(text, path):
    """The checked Spec of `text`, read from `path` (its folder is where relative paths
    start). Raises SpecError naming file:line:col."""
    root = read_spec_text(text, path)
    top = _mapping(root, "the spec")
    for k in top:
        if k not in TOP_KEYS:
            close = difflib.get_close_matches(k, TOP_KEYS, n=1)
            hint = f" (did you mean '{close[0]}'?)" if close else ""
            raise root.key(k).error(f"unknown key '{k}'{hint}: a spec has {', '.join(TOP_KEYS)}")
    if "scenes" not in top:
        raise root.error("the spec needs 'scenes'")
    folder = os.path.dirname(os.path.abspath(path))
    scene_entries = _scenes(top["scenes"], folder)
    scenes = [(label, path) for label, path, _ in scene_entries]

    all_keys = {}

    def settings(section, what):
        out, key_nodes = {}, []
        for name, value in _mapping(section, what).items():
            key_node = section.key(name)
            s = setting_of(key_node)
            if s.name in out:
                raise value.error(f"{s.name} is given twice")
            out[s.name] = (s, value)
            if what != "'reference'":
                all_keys[s.name] = key_node
            elif s.is_generator_value:
                raise key_node.error("a reference renders the job's own scene: it cannot set a generator's field")
            if s.is_define:
                key_nodes.append(key_node)
        return out, key_nodes

    fixed, axes, reference = {}, [], None
    define_nodes = []
    if "options" in top:
        given, d = settings(top["options"], "'options'")
        define_nodes += d
        fixed = {n: check_value(s, v) for n, (s, v) in given.items()}
    groups = [[]]
    if "axes" in top:
        # One mapping, or a list of mappings (groups): the jobs are each group's product.
        listed = isinstance(top["axes"].value, list)
        group_nodes = top["axes"].value if listed else [top["axes"]]
        if not group_nodes:
            raise top["axes"].error("'axes' lists no group: a mapping (name: values), or a list of them")
        groups = []
        for g in group_nodes:
            given, d = settings(g, "a group of 'axes'" if listed else "'axes'")
            define_nodes += d
            group = []
            for n, (s, v) in given.items():
                if n in fixed:
                    raise v.error(f"{n} is both an option and an axis")
                group.append((n, _axis_values(s, v)))
            groups.append(group)
        merged = {}
        for group in groups:
            for n, values in group:
                merged.setdefault(n, [])
                merged[n] += [x for x in values if x not in merged[n]]
        axes = list(merged.items())
    if "reference" in top:
        given, d = settings(top["reference"], "'reference'")
        define_nodes += d
        reference = {n: check_value(s, v) for n, (s, v) in given.items()}
        if not reference:
            raise top["reference"].error("the reference sets nothing: it would be every job itself")
    _check_defines(define_nodes, scenes)
    _check_generators(scene_entries, all_keys)
    repeats = _number(top["repeats"], "'repeats'", integer=True) if "repeats" in top else 1
    time_limit = _number(top["time_limit"], "'time_limit' (seconds)") if "time_limit" in top else None
    frames = _frames(top["frames"]) if "frames" in top else None
    if frames is not None and reference is not None:
        raise top["frames"].error("a spec with frames has no reference (render the path, then compare its frames)")
    images = None
    if "images" in top:
        # An axis of some groups but not all varies too (a job of the others has its default).
        varying = [n for n, v in axes if len(v) > 1 or any(n not in dict(g) for g in groups)]
        varying += ["scene"] * (len(scenes) > 1) + ["repeat"] * (repeats > 1)
        varying += ["frame"] * (frames is not None and len(frames.cameras) > 1)
        images = _image_pattern(top["images"], folder, varying, [n for n, _ in axes] + ["frame"] * (frames is not None))
    return Spec(os.path.abspath(path), scenes, fixed, axes, repeats, reference, images, time_limit, frames, groups)


def load_spec(path):
    """The checked Spec in the file `path` (SpecError for a missing or bad one)."""
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except OSError as e:
        raise SpecError(f"{path}: cannot read the spec: {e.strerror}") from None
    return parse_spec(text, path)
