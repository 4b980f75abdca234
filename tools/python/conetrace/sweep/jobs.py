"""A spec's jobs and their keys.

A job's key is a hash of everything that decides its result: the scene file's bytes and
those of the mesh files it names, the load options, the -D defines, the render options
(those at their default left out, so that naming a default changes nothing), the repeat
index and the code version (the package's version and a hash of its compiled extension,
so that a rebuild with any change of the renderer gives new keys). A sweep run again skips
the keys its database holds as done.
"""
import functools
import hashlib
import importlib.metadata
import json
import os
import re
from dataclasses import dataclass, field

import conetrace

from .scene_generators import GENERATOR_PREFIX, Generator
from .spec import DEFINE_PREFIX, _LOAD, _RENDER

_FIELD_NAME = re.compile(r"\{([^{}:]*)[^{}]*\}")
KEY_LENGTH = 20  # hex digits of SHA-256 kept: 80 bits, no collision in any sweep


def _digest(*parts):
    h = hashlib.sha256()
    for p in parts:
        h.update(p if isinstance(p, bytes) else json.dumps(p, sort_keys=True).encode())
        h.update(b"\0")
    return h.hexdigest()[:KEY_LENGTH]


@functools.lru_cache(maxsize=None)
def code_version():
    """conetrace's version and the first 12 hex digits of its extension's SHA-256."""
    h = hashlib.sha256()
    with open(conetrace._conetrace.__file__, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    try:
        version = importlib.metadata.version("conetrace")
    except importlib.metadata.PackageNotFoundError:
        version = "unknown"
    return f"{version}+{h.hexdigest()[:12]}"


def _mesh_files(scene, folder):
    """The mesh files a .json scene's shapes name (relative to its folder), found anywhere
    in it (shapes may nest in groups)."""
    found = []

    def walk(x):
        if isinstance(x, dict):
            if x.get("type") == "mesh" and isinstance(x.get("file"), str):
                found.append(os.path.join(folder, x["file"]))
            for v in x.values():
                walk(v)
        elif isinstance(x, list):
            for v in x:
                walk(v)
    walk(scene)
    return found


@functools.lru_cache(maxsize=None)
def scene_digest(path):
    """A hash of the scene file's bytes and of each mesh file it names (a missing one
    counts as missing: its job fails with the loader's error)."""
    with open(path, "rb") as f:
        data = f.read()
    parts = [data]
    if path.lower().endswith(".json"):
        try:
            scene = json.loads(data)
        except ValueError:
            scene = None
        for mesh in sorted(set(_mesh_files(scene, os.path.dirname(path)))):
            try:
                with open(mesh, "rb") as f:
                    parts += [mesh.encode(), f.read()]
            except OSError:
                parts += [mesh.encode(), b"missing"]
    return _digest(*parts)


def _without_defaults(options):
    return {k: v for k, v in options.items() if v != _RENDER[k]["default"]}


@dataclass
class Job:
    index: int  # its place in the spec's order
    key: str
    scene_label: str  # the scene as the spec writes it
    scene_path: str
    scene_key: str  # what a worker caches a loaded scene by
    load_options: dict
    defines: dict
    options: dict  # render options (as render()'s keywords)
    repeat: int
    params: dict  # what the table records: scene, repeat, every option and define the spec sets
    image: str = None  # where to write the image, or None
    reference: dict = field(default=None)  # {key, scene_key, options, ...} or None
    time_limit: float = None
    generator: Generator = None  # a generated scene's program, which makes scene_path
    generator_values: dict = None  # {field: value} of its G. settings
    frame: int = None  # with a camera path (spec `frames`): this job's frame
    path: "FramePath" = None  # and the path, shared by the combination's frames

    def payload(self):
        """What a worker needs (a plain dict: it goes through pickling and Dask)."""
        return {k: getattr(self, k) for k in ("key", "scene_path", "scene_key", "load_options", "defines",
                                              "options", "image", "reference")}


@dataclass
class FramePath:
    """One combination's camera path: its frames are rendered by one renderer per worker,
    which keeps it by `key` (the scene, the options and the path)."""
    key: str
    cameras: list


class FrameChunk:
    """Consecutive frames of one path, run as one task by a worker (conetrace.batch: the
    accelerator built once, each image written while the next frame renders); each frame
    is still its own job and row."""

    def __init__(self, jobs):
        self.jobs = jobs
        first = jobs[0]
        self.key = "frames-" + "-".join(j.key for j in jobs[:1]) + f"-{len(jobs)}"
        self.index = first.index
        self.params = dict(first.params, frames=f"{jobs[0].frame}..{jobs[-1].frame}")
        limit = first.time_limit
        self.time_limit = limit * len(jobs) if limit is not None else None

    def payload(self):
        first = self.jobs[0]
        return dict(first.payload(), image=None, path_key=first.path.key, cameras=first.path.cameras,
                    frames=[{"key": j.key, "frame": j.frame, "image": j.image} for j in self.jobs])


def frame_chunks(jobs, chunk):
    """The jobs with each path's frames grouped `chunk` at a time (in their order); other
    jobs as they are."""
    out, run = [], []
    for job in jobs:
        if run and (job.path is None or job.path.key != run[0].path.key or len(run) == chunk):
            out.append(FrameChunk(run))
            run = []
        if job.path is None:
            out.append(job)
        else:
            run.append(job)
    if run:
        out.append(FrameChunk(run))
    return out


def _split(settings):
    """{name: value} of a spec into (load options, defines, render options)."""
    load, defines, render = {}, {}, {}
    for name, value in settings.items():
        if name.startswith(GENERATOR_PREFIX):
            continue
        if name.startswith(DEFINE_PREFIX):
            defines[name[len(DEFINE_PREFIX):]] = value
        elif name in _LOAD:
            load[name] = value
        else:
            render[name] = value
    return load, defines, render


def _scene_key(digest, load, defines):
    return _digest("scene", digest, load, defines)


def _field_text(value):
    if isinstance(value, list):
        return "x".join(_field_text(v) for v in value)
    text = str(value).lower() if isinstance(value, bool) else str(value)
    return re.sub(r"[^A-Za-z0-9._+-]", "_", text)


def image_path(pattern, job):
    """The pattern's {fields} replaced by the job's values (made safe for a file name)."""
    values = dict(job.params, scene=os.path.splitext(os.path.basename(job.scene_label))[0], repeat=job.repeat,
                  key=job.key, index=job.index)
    for name in _FIELD_NAME.findall(pattern):  # an axis of another group: this job has its default
        if name not in values and name in _RENDER:
            values[name] = _RENDER[name]["default"]

    def one(m):
        name, _, fmt = m.group(1).partition(":")
        return format(values[name], fmt) if fmt else _field_text(values[name])
    return re.sub(r"\{([^{}]*)\}", one, pattern)


def expand(spec, refs_folder=None, scenes_folder=None):
    """The spec's jobs, in order. refs_folder: where the reference images are cached (a
    job's reference carries its file there); scenes_folder: where generated scenes go."""
    version = code_version()
    jobs = []
    frames = spec.frames
    for label, path, axis_values, repeat in spec.combinations():
        settings = dict(spec.fixed, **axis_values)
        load, defines, options = _split(settings)
        generator, generator_values = None, None
        if isinstance(path, Generator):
            generator = path
            generator_values = {k[len(GENERATOR_PREFIX):]: v for k, v in settings.items()
                                if k.startswith(GENERATOR_PREFIX) and k[len(GENERATOR_PREFIX):] in generator.fields()}
            digest = _digest("generated", generator.key(generator_values))
            label = generator.label_for(generator_values)
            path = generator.scene_path(scenes_folder or os.path.join(spec.folder, "generated"), generator_values)
        else:
            digest = scene_digest(path)
        key = _digest("job", digest, load, defines, _without_defaults(options), repeat, version)
        params = {"scene": label, "repeat": repeat, **settings}
        combination = []
        if frames is None:
            combination.append(Job(len(jobs), key, label, path, _scene_key(digest, load, defines), load, defines,
                                   options, repeat, params, time_limit=spec.time_limit, generator=generator,
                                   generator_values=generator_values))
        else:
            fp = FramePath(_digest("path", key, frames.described), frames.cameras)
            for i, camera in enumerate(frames.cameras):
                combination.append(Job(len(jobs) + i, _digest("frame", key, i, camera), label, path,
                                       _scene_key(digest, load, defines), load, defines, options, repeat,
                                       dict(params, frame=i), time_limit=spec.time_limit, generator=generator,
                                       generator_values=generator_values, frame=i, path=fp))
        for job in combination:
            if spec.images:
                job.image = image_path(spec.images, job)
        if spec.reference is not None:  # (a spec with frames has none: spec.py)
            job = combination[0]
            r_load, r_defines, r_options = _split(dict(settings, **spec.reference))
            r_key = _digest("reference", digest, r_load, r_defines, _without_defaults(r_options), version)
            job.reference = {"key": r_key, "scene_key": _scene_key(digest, r_load, r_defines), "load_options": r_load,
                             "defines": r_defines, "options": r_options,
                             "file": os.path.join(refs_folder, f"{r_key}.npy") if refs_folder else None}
        jobs += combination
    return jobs
