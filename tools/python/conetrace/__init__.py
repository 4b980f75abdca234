"""conetrace: ray tracing with cones (Amanatides 1984) from Python.

    import conetrace
    scene = conetrace.load("scenes/six_spheres.json", defines={"resolution": [64, 64]})
    image = scene.render(accel="brute", warnock=True)   # every `conetrace render` option
    image.rgba.shape, image.stats["counters"]["hits"]
    image.write("six.exr"); image.write("six.png")

Every option of `conetrace render` that sets the render is a keyword of `render()` with the
same name (dashes as underscores) and default; those that set the scene's loading
(`cylinder_segments`, `max_memory`) are keywords of `load()`. Both come from the renderer's
one option table (`OPTIONS`), so a new CLI option appears here with no new code. The
outputs, `--stats`, `--pixel`, `-q` and `--no-partial` stay CLI-only: an `Image` holds the
pixels and the stats, and writes EXR and PNG itself.

Rendering releases the GIL; Ctrl-C stops a render (KeyboardInterrupt). Scene errors
raise `SceneError` (its message names file:line:col and shows the line), bad options
`UsageError` (both are ValueErrors) or TypeError for an unknown keyword.
"""
import difflib
import inspect
import json
import os
import warnings

from . import _conetrace
from ._conetrace import SceneError, UsageError

__all__ = ["OPTIONS", "Image", "Scene", "SceneError", "UsageError", "load", "read_image", "render"]

# Every option of `conetrace render` (but its scene), as the CLI lists them: dicts with
# name, flag, group, scope ("render", "load" or "cli"), type, default, help, choices, and
# min and max for numbers.
OPTIONS = tuple(_conetrace.option_table())
_RENDER = {o["name"]: o for o in OPTIONS if o["scope"] == "render"}
_LOAD = {o["name"]: o for o in OPTIONS if o["scope"] == "load"}
_OCIO_CONFIG = os.path.join(os.path.dirname(os.path.abspath(__file__)), "ocio", "config.ocio")


def _check_keywords(given, allowed, function):
    for name in given:
        if name not in allowed:
            close = difflib.get_close_matches(name, list(allowed), n=1)
            hint = f" (did you mean '{close[0]}'?)" if close else ""
            raise TypeError(f"{function}() got an unexpected keyword argument '{name}'{hint}")


def _define_text(value):
    # -D's value text: a string as given (the loader takes it as JSON if it parses, else as
    # a string), anything else as JSON.
    return value if isinstance(value, str) else json.dumps(value)


class Scene:
    """A loaded scene: render it as often as wanted, change its camera between renders."""

    def __init__(self, loaded):
        self._loaded = loaded

    @property
    def name(self):
        """The file it was loaded from (or the name given to a dict scene)."""
        return self._loaded.name

    @property
    def counts(self):
        """Primitives and lights: {"spheres": N, "polygons": N, "planes": N, "lights": N}."""
        return self._loaded.counts

    @property
    def warnings(self):
        """The loader's warnings (also issued as Python warnings when loading)."""
        return self._loaded.warnings

    @property
    def camera(self):
        """The camera: {"from", "at", "up", "fov_deg", "resolution"} (a copy)."""
        return self._loaded.camera()

    def set_camera(self, **changes):
        """Changes any of from_ (or "from"), at, up (3 numbers each), fov_deg, resolution
        ([width, height]); the others stay."""
        if "from_" in changes:
            changes["from"] = changes.pop("from_")
        self._loaded.set_camera(changes)

    def to_dict(self):
        """The scene as loaded (NFF, meshes, cylinders, params and -D resolved) as a dict
        of the .json format: conetrace.load(scene.to_dict()) renders the same pixels, and an
        edited copy loads as a changed scene. A new dict each call."""
        return self._loaded.to_dict()

    def render(self, **options):
        """Renders the scene: see conetrace.render."""
        return render(self, **options)


class Image:
    """One render: its film as NumPy arrays, its stats, and writers."""

    def __init__(self, rendered):
        self._rendered = rendered
        self._stats = None
        self.pixels = _conetrace.pixels(rendered)  # (height, width, channels) float32, read-only

    @property
    def width(self):
        return self._rendered.width

    @property
    def height(self):
        return self._rendered.height

    @property
    def channels(self):
        """The channel names, in the order of `pixels` and of the EXR."""
        return self._rendered.channels

    @property
    def rgba(self):
        """Linear RGB and coverage: (height, width, 4) float32."""
        return self.pixels[:, :, :4]

    @property
    def aovs(self):
        """Every channel after RGBA by name (Z, count.candidates, ...): (height, width) each."""
        return {name: self.pixels[:, :, i] for i, name in enumerate(self.channels) if i >= 4}

    def __getitem__(self, name):
        """One channel by its name ("R", "Z", "count.hits", ...): (height, width)."""
        return self.pixels[:, :, self.channels.index(name)]

    @property
    def stats(self):
        """The stats as `conetrace render --stats` writes them (the same code), as a dict."""
        if self._stats is None:
            self._stats = json.loads(self._rendered.stats_json)
        return self._stats

    def write(self, path):
        """Writes NAME.exr (linear RGBA and every AOV) or NAME.png (OCIO display transform)."""
        path = os.fspath(path)
        ext = os.path.splitext(path)[1].lower()
        if ext == ".exr":
            self._rendered.write_exr(path)
        elif ext == ".png":
            self._rendered.write_png(path, _OCIO_CONFIG)
        else:
            raise UsageError(f"{path}: the output must end in .exr or .png")


def load(source, defines=None, *, name=None, **options):
    """Loads a scene from a file path (.json, .nff, .obj, .ply, .off) or from a dict shaped
    as the .json format (then named `name`, "scene.json" by default, in messages).

    defines: {name: value}, as `-D name=value` (a str is taken as the CLI takes it).
    options: the load keywords, cylinder_segments and max_memory (as the CLI's).
    Raises SceneError (file:line:col) for a bad scene.
    """
    _check_keywords(options, _LOAD, "load")
    defs = {k: _define_text(v) for k, v in (defines or {}).items()}
    if isinstance(source, dict):
        text = json.dumps(source, indent=2)
        loaded = _conetrace.load_text(text, name or "scene.json", defs, options)
    else:
        loaded = _conetrace.load_file(os.fspath(source), defs, options)
    for w in loaded.warnings:
        warnings.warn(w, stacklevel=2)
    return Scene(loaded)


def render(scene, **options):
    """Renders `scene` (a Scene, a path or a dict) with the options of `conetrace render`
    as keywords of the same names and defaults (see OPTIONS). Returns an Image."""
    _check_keywords(options, _RENDER, "render")
    if not isinstance(scene, Scene):
        scene = load(scene)
    return Image(_conetrace.render(scene._loaded, options))


def read_image(path):
    """Reads an EXR or PNG as conetrace compare does: (channel names, (height, width,
    channels) float32 array). Raises SceneError for a file that is not a readable image."""
    return _conetrace.read_image(os.fspath(path))


def _keyword_signature(head, table):
    params = list(head)
    params += [inspect.Parameter(n, inspect.Parameter.KEYWORD_ONLY, default=o["default"]) for n, o in table.items()]
    return inspect.Signature(params)


def _options_doc(table):
    return "\n".join(f"    {n}={o['default']!r}: {o['help']}" for n, o in table.items())


# What help() and editors show: the keywords from the table, with their defaults.
_P = inspect.Parameter
render.__signature__ = _keyword_signature([_P("scene", _P.POSITIONAL_OR_KEYWORD)], _RENDER)
render.__doc__ += "\n\nOptions:\n" + _options_doc(_RENDER)
Scene.render.__signature__ = _keyword_signature([_P("self", _P.POSITIONAL_OR_KEYWORD)], _RENDER)
load.__signature__ = _keyword_signature(
    [_P("source", _P.POSITIONAL_OR_KEYWORD), _P("defines", _P.POSITIONAL_OR_KEYWORD, default=None),
     _P("name", _P.KEYWORD_ONLY, default=None)], _LOAD)
load.__doc__ += "\nOptions:\n" + _options_doc(_LOAD)
