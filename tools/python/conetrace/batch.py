"""Batch rendering: many frames of one scene from a path of cameras, in one process.

    import conetrace
    from conetrace import batch
    scene = conetrace.load("scenes/six_spheres.json")
    cameras = batch.orbit(center=[0, 0, 0.9], radius=11.3, height=2.6, count=64)
    done = batch.render_frames(scene, cameras, "frames/six_{frame:04d}.exr", accel="brute")
    done.frames_per_second

The accelerator is built once for the whole path (only the fat rays' prisms follow the eye:
tools/render_api/frame_renderer.h), so a frame equals a single render from its camera bit
for bit. Each image is written on a writer thread while the next frame renders (a bounded
queue: at most `queue` rendered frames wait), through core/image_io's atomic writes (a
temporary beside the target, renamed over it: never a half-written file). The output
names come from a pattern with {frame} (a format spec allowed: {frame:04d}), checked with
its folder before the first frame renders. A failed write stops the batch: no new frame
starts, and BatchWriteError names the frame and why once the frames before it are written.
"""
import math
import os
import queue as queue_module
import re
import threading
import time
from dataclasses import dataclass, field

from . import _conetrace

__all__ = ["BatchWriteError", "Batch", "FrameResult", "Frames", "check_pattern", "frame_path", "keyframes", "orbit",
           "render_frames", "render_with"]

_FIELD = re.compile(r"\{([^{}]*)\}")
IMAGE_EXTENSIONS = (".exr", ".png")


class BatchWriteError(OSError):
    """A frame's image could not be written (the frames before it were)."""

    def __init__(self, frame, path, reason):
        super().__init__(f"frame {frame}: cannot write {path}: {reason}")
        self.frame, self.path, self.reason = frame, path, reason


def _vec(v, what):
    try:
        x = [float(c) for c in v]
    except (TypeError, ValueError):
        raise ValueError(f"{what}: expected 3 numbers, got {v!r}") from None
    if len(x) != 3 or not all(math.isfinite(c) for c in x):
        raise ValueError(f"{what}: expected 3 finite numbers, got {v!r}")
    return x


def orbit(center, radius, height, count, *, start_deg=0.0, turns=1.0, fov_deg=None):
    """`count` cameras on a circle of `radius` about the vertical (z) axis through `center`,
    `height` above it, each looking at `center`, evenly spaced over `turns` turns from
    `start_deg` (0: on the -y side of the centre, where the JSON scenes' cameras look from,
    then anticlockwise seen from above); the last frame stops one step short of a closed
    loop's first."""
    c = _vec(center, "orbit center")
    if not (isinstance(count, int) and count >= 1):
        raise ValueError(f"orbit count: expected a whole number of frames >= 1, got {count!r}")
    if not (radius > 0 and math.isfinite(radius)):
        raise ValueError(f"orbit radius: expected a positive number, got {radius!r}")
    cameras = []
    for i in range(count):
        a = math.radians(start_deg) + 2 * math.pi * turns * i / count
        cam = {"from": [c[0] + radius * math.sin(a), c[1] - radius * math.cos(a), c[2] + height], "at": list(c),
               "up": [0.0, 0.0, 1.0]}
        if fov_deg is not None:
            cam["fov_deg"] = float(fov_deg)
        cameras.append(cam)
    return cameras


def keyframes(keys, count):
    """`count` cameras through the keyframes `keys` (dicts of from, at and optionally up and
    fov_deg; at least 2), each piece between two keys linear and given frames in proportion
    to its length in keys, the first frame at the first key and the last at the last."""
    if not isinstance(keys, (list, tuple)) or len(keys) < 2:
        raise ValueError("keyframes: expected a list of at least 2 keys")
    if not (isinstance(count, int) and count >= 2):
        raise ValueError(f"keyframes count: expected a whole number of frames >= 2, got {count!r}")
    parsed = []
    for i, k in enumerate(keys):
        if not isinstance(k, dict) or "from" not in k or "at" not in k:
            raise ValueError(f"keyframe {i}: expected a dict with from and at (and optionally up, fov_deg)")
        unknown = set(k) - {"from", "at", "up", "fov_deg"}
        if unknown:
            raise ValueError(f"keyframe {i}: unknown {', '.join(sorted(unknown))} (from, at, up, fov_deg)")
        parsed.append({"from": _vec(k["from"], f"keyframe {i} from"), "at": _vec(k["at"], f"keyframe {i} at"),
                       "up": _vec(k.get("up", [0, 0, 1]), f"keyframe {i} up"),
                       "fov_deg": float(k["fov_deg"]) if "fov_deg" in k else None})
    has_fov = [p["fov_deg"] is not None for p in parsed]
    if any(has_fov) and not all(has_fov):
        raise ValueError("keyframes: give fov_deg in every key or in none")
    cameras = []
    for f in range(count):
        s = f * (len(parsed) - 1) / (count - 1)
        i = min(int(s), len(parsed) - 2)
        t = s - i
        a, b = parsed[i], parsed[i + 1]
        cam = {k: [x + t * (y - x) for x, y in zip(a[k], b[k])] for k in ("from", "at", "up")}
        if a["fov_deg"] is not None:
            cam["fov_deg"] = a["fov_deg"] + t * (b["fov_deg"] - a["fov_deg"])
        cameras.append(cam)
    return cameras


def check_pattern(pattern, count):
    """Checks an output pattern for `count` frames before any renders: it names {frame}
    (with an optional format spec such as {frame:04d}) and no other field, ends in .exr or
    .png, gives every frame its own name, and its folder exists and is writable. Raises
    ValueError saying which."""
    fields = _FIELD.findall(pattern)
    names = {f.split(":", 1)[0] for f in fields}
    if "frame" not in names:
        raise ValueError(f"{pattern}: the output pattern needs {{frame}} (e.g. out/f{{frame:04d}}.exr)")
    other = names - {"frame"}
    if other:
        raise ValueError(f"{pattern}: the output pattern's only field is {{frame}}, not "
                         + ", ".join(f"{{{n}}}" for n in sorted(other)))
    try:
        paths = [frame_path(pattern, i) for i in range(count)]
    except (ValueError, TypeError) as e:
        raise ValueError(f"{pattern}: a bad format in the output pattern: {e}") from None
    if os.path.splitext(paths[0])[1].lower() not in IMAGE_EXTENSIONS:
        raise ValueError(f"{pattern}: the output must end in .exr or .png")
    if len(set(paths)) != len(paths):
        raise ValueError(f"{pattern}: two frames would get one name")
    folders = {os.path.dirname(os.path.abspath(p)) for p in paths}
    for folder in sorted(folders):
        if not os.path.isdir(folder):
            raise ValueError(f"{pattern}: the folder {folder} does not exist")
        if not os.access(folder, os.W_OK | os.X_OK):
            raise ValueError(f"{pattern}: the folder {folder} is not writable")
    for p in paths:
        if os.path.isdir(p):
            raise ValueError(f"{p}: the output is a directory")
    return paths


def frame_path(pattern, frame):
    """The pattern with {frame} (and its format spec) replaced by `frame`."""
    def one(m):
        name, _, spec = m.group(1).partition(":")
        if name != "frame":
            raise ValueError(f"unknown field {{{name}}}")
        return format(frame, spec)
    return _FIELD.sub(one, pattern)


@dataclass
class FrameResult:
    frame: int
    path: str  # None when the frame was rendered but not written (no pattern)
    render_s: float
    write_s: float = 0.0  # on the writer thread, beside the next frame's render
    stats: dict = None
    error: str = None


@dataclass
class Batch:
    frames: list = field(default_factory=list)  # FrameResult, in frame order
    wall_s: float = 0.0  # from the first frame's render to the last frame's write
    build_s: float = 0.0  # the accelerator's one build (before the first frame: not in wall_s)

    @property
    def frames_per_second(self):
        return len(self.frames) / self.wall_s if self.wall_s > 0 else float("inf")


class Frames:
    """The renderer of a camera path (conetrace._conetrace.Frames): the scene's accelerator
    built once; render(i) renders frame i (an Image)."""

    def __init__(self, scene, cameras, **options):
        from . import _RENDER, _check_keywords

        _check_keywords(options, _RENDER, "Frames")
        self.cameras = [_camera_changes(c, i) for i, c in enumerate(cameras)]
        self._frames = _conetrace.frames(scene._loaded, options, self.cameras)

    def __len__(self):
        return self._frames.count

    @property
    def build_s(self):
        return self._frames.build_s

    def render(self, i):
        from . import Image

        return Image(self._frames.render(i))


def _camera_changes(c, i):
    if not isinstance(c, dict):
        raise ValueError(f"frame {i}'s camera: expected a dict of from, at, up, fov_deg")
    c = dict(c)
    if "from_" in c:
        c["from"] = c.pop("from_")
    return c


def render_frames(scene, cameras, pattern=None, *, paths=None, indices=None, queue=2, on_frame=None, **options):
    """Renders the frames of `cameras` (dicts of from, at, up, fov_deg: each changes the
    scene's camera) in order, writing frame i to the pattern's name for i (check_pattern)
    on a writer thread (or to paths[i], `paths` a dict or list of names already checked;
    neither: nothing is written). `indices`: the frames to render (default all);
    `on_frame(result)` is called on the writer thread as each frame is written. `options`:
    render()'s keywords. Returns a Batch; raises BatchWriteError when a write fails (no
    later frame renders), ValueError for a bad pattern or camera before any frame renders."""
    if isinstance(scene, (str, os.PathLike, dict)):
        from . import load
        scene = load(scene)
    cameras = list(cameras)
    if pattern is not None:
        if paths is not None:
            raise ValueError("render_frames: a pattern or paths, not both")
        paths = check_pattern(pattern, len(cameras))
    frames = Frames(scene, cameras, **options)
    return render_with(frames, range(len(cameras)) if indices is None else indices, paths, queue=queue,
                       on_frame=on_frame)


def render_with(frames, indices, paths=None, *, queue=2, on_frame=None):
    """render_frames with a Frames renderer already made (a sweep's worker keeps one per
    path across its chunks of frames)."""
    indices = list(indices)
    for i in indices:
        if not (isinstance(i, int) and 0 <= i < len(frames)):
            raise ValueError(f"frame {i!r} is not one of the path's {len(frames)} frames")
    if queue < 1:
        raise ValueError("queue: at least 1 frame")
    batch = Batch(build_s=frames.build_s)
    todo = queue_module.Queue(maxsize=queue)
    failure = []  # the first write's failure, seen by the render loop before its next frame

    def write_all():
        while True:
            item = todo.get()
            if item is None:
                return
            image, result = item
            if failure:  # after a failure: drop what is queued, write nothing more
                continue
            t = time.perf_counter()
            try:
                if result.path is not None:
                    image.write(result.path)
            except Exception as e:  # noqa: BLE001 (any write failure is the batch's error)
                result.error = str(e) or type(e).__name__
                failure.append(BatchWriteError(result.frame, result.path, result.error))
                continue
            result.write_s = time.perf_counter() - t
            batch.frames.append(result)
            if on_frame is not None:
                try:
                    on_frame(result)
                except BaseException as e:  # noqa: BLE001 (stops the batch as a failed write would)
                    failure.append(e)

    writer = threading.Thread(target=write_all, name="conetrace-writer", daemon=True)
    writer.start()
    started = time.perf_counter()
    try:
        for i in indices:
            if failure:
                break
            t = time.perf_counter()
            image = frames.render(i)
            path = paths.get(i) if isinstance(paths, dict) else (paths[i] if paths is not None else None)
            result = FrameResult(i, path, time.perf_counter() - t, stats=image.stats)
            todo.put((image, result))  # waits while `queue` frames are already waiting
    finally:
        todo.put(None)
        writer.join()
    batch.wall_s = time.perf_counter() - started
    if failure:
        raise failure[0]
    return batch
