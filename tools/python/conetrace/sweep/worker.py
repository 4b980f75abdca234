"""A sweep worker: one long-lived process that runs jobs one at a time and keeps the scenes
it loaded (with their accelerators) and the reference images it read across jobs.

Started by runner.Runner as `python -m conetrace.sweep.worker FD`, FD being its end of a
socket pair: it says it is ready, then answers each job (a dict, jobs.Job.payload) with its
result (a dict: status "done" with the stats, timings and errors against the reference, or
"failed" with the error). A job's own failure (a bad scene, a render error) is its result;
the process itself ends when the driver's end closes.
"""
import collections
import os
import socket
import sys
import time
import traceback
import warnings

from . import wire

SCENES_KEPT = 4  # loaded scenes kept, the last used first (a sweep's jobs come scene by scene)
REFERENCES_KEPT = 8
PATHS_KEPT = 2  # camera paths' renderers (each holds its scene's accelerator)


class _Kept(collections.OrderedDict):
    """A small least-recently-used map."""

    def __init__(self, size):
        super().__init__()
        self.size = size

    def get_or_make(self, key, make):
        if key in self:
            self.move_to_end(key)
            return self[key], False
        value = make()
        self[key] = value
        while len(self) > self.size:
            self.popitem(last=False)
        return value, True


class JobRunner:
    """Runs job payloads in this process, keeping scenes and references across them."""

    def __init__(self, threads=0):
        import conetrace  # here, so that the driver never loads the renderer for a worker

        self.conetrace = conetrace
        self.threads = threads  # for a job whose spec does not set threads: 0 = every core
        self.scenes = _Kept(SCENES_KEPT)
        self.references = _Kept(REFERENCES_KEPT)
        self.paths = _Kept(PATHS_KEPT)

    def _scene(self, s):
        return self.scenes.get_or_make(
            s["scene_key"], lambda: self.conetrace.load(s["scene_path"], s["defines"], **s["load_options"]))

    def _render(self, scene, options):
        options = dict(options)
        if "threads" not in options and self.threads:
            options["threads"] = self.threads
        return scene.render(**options)

    def _reference_rgba(self, payload):
        """The job's reference image, R, G, B and A (a cache file written before the alpha
        was kept holds R, G, B only: its alpha errors are NULL)."""
        ref = payload["reference"]

        def make():
            path = ref.get("file")
            if path and os.path.exists(path):
                return wire.load_array(path)
            scene, _ = self._scene(dict(ref, scene_path=payload["scene_path"]))
            rgba = self._render(scene, ref["options"]).rgba.copy()
            if path:
                wire.save_array(path, rgba)
            return rgba
        return self.references.get_or_make(ref["key"], make)[0]

    def _run_frames(self, payload, started):
        """A chunk of a camera path's frames (jobs.FrameChunk): one result per frame, each
        done once its image is written; a failed write fails its frame and those after it."""
        from .. import batch

        scene, loaded = self._scene(payload)
        load_s = time.perf_counter() - started if loaded else 0.0
        options = dict(payload["options"])
        if "threads" not in options and self.threads:
            options["threads"] = self.threads
        frames, built = self.paths.get_or_make(
            payload["path_key"], lambda: batch.Frames(scene, payload["cameras"], **options))
        wanted = payload["frames"]
        paths = {}
        for f in wanted:
            if f["image"]:
                os.makedirs(os.path.dirname(os.path.abspath(f["image"])), exist_ok=True)
                paths[f["frame"]] = f["image"]
        results = {}
        last = [time.perf_counter()]

        def finished(r):
            now = time.perf_counter()
            stats = dict(r.stats)
            stats["time"] = dict(stats.get("time") or {}, write_s=r.write_s)
            results[r.frame] = {"status": "done", "stats": stats, "scene_cached": not loaded,
                                "render_wall_s": r.render_s, "job_s": now - last[0],
                                "load_s": load_s if not results else 0.0}
            last[0] = now
        error = None
        try:
            batch.render_with(frames, [f["frame"] for f in wanted], paths, on_frame=finished)
        except Exception as e:  # noqa: BLE001 (the frames not written fail with it)
            error = str(e) or type(e).__name__
        return {"status": "done" if error is None else "failed", "job_s": time.perf_counter() - started,
                "accel_built": built,
                "frames": [results.get(f["frame"]) or {"status": "failed", "error": error or "not rendered"}
                           for f in wanted]}

    def run(self, payload):
        started = time.perf_counter()
        try:
            if payload.get("frames") is not None:
                return self._run_frames(payload, started)
            if payload.get("reference_only"):
                self._reference_rgba(payload)
                return {"status": "done", "job_s": time.perf_counter() - started}
            scene, loaded = self._scene(payload)
            load_s = time.perf_counter() - started if loaded else 0.0
            t = time.perf_counter()
            image = self._render(scene, payload["options"])
            result = {"status": "done", "stats": image.stats, "load_s": load_s,
                      "render_wall_s": time.perf_counter() - t, "scene_cached": not loaded}
            if payload.get("reference"):
                result.update(errors_against(image.rgba, self._reference_rgba(payload)))
            if payload.get("image"):
                write_atomically(image, payload["image"])
            result["job_s"] = time.perf_counter() - started
            return result
        except Exception as e:  # the job's own failure: recorded, the worker goes on
            message = str(e) or type(e).__name__
            if not isinstance(e, (ValueError, TypeError, OSError)):
                message = "".join(traceback.format_exception_only(type(e), e)).strip()
            return {"status": "failed", "error": message, "job_s": time.perf_counter() - started}


CHANNELS = "rgba"
FLIP_INSTALL = "NVIDIA's FLIP; to install it: .venv/bin/pip install flip-evaluator"


def errors_against(image, ref):
    """The image's errors against its reference (both H x W x 3 or 4, R, G, B[, A]):
    rel_rmse (the RMSE over R, G, B over the reference's mean R, G, B, as the benchmarks
    compute it) and mean_abs_error over R, G, B; per channel c of r, g, b, a, rel_rmse_c
    (the channel's RMSE over the reference's mean of it) and mean_abs_error_c, None for
    alpha where either image has none; flip, the mean LDR-FLIP (flip_errors), None with
    `flip_unavailable` saying why when flip_evaluator is missing."""
    import numpy as np

    if image.shape[:2] != ref.shape[:2]:
        raise ValueError(f"the image is {image.shape[1]}x{image.shape[0]} but its reference "
                         f"{ref.shape[1]}x{ref.shape[0]}: the reference must not change the resolution")
    channels = min(image.shape[2], ref.shape[2])
    d = image[:, :, :channels].astype(np.float64) - ref[:, :, :channels]
    rgb = d[:, :, :3]
    rmse = float(np.sqrt(np.mean(rgb * rgb)))
    mean = float(np.mean(ref[:, :, :3]))
    out = {"rel_rmse": rmse / mean if mean > 0 else float("inf"), "mean_abs_error": float(np.mean(np.abs(rgb)))}
    for i, c in enumerate(CHANNELS):
        if i >= channels:
            out[f"rel_rmse_{c}"] = out[f"mean_abs_error_{c}"] = None
            continue
        c_rmse = float(np.sqrt(np.mean(d[:, :, i] ** 2)))
        c_mean = float(np.mean(ref[:, :, i]))
        out[f"rel_rmse_{c}"] = c_rmse / c_mean if c_mean > 0 else (0.0 if c_rmse == 0 else float("inf"))
        out[f"mean_abs_error_{c}"] = float(np.mean(np.abs(d[:, :, i])))
    out.update(flip_errors(image, ref))
    return out


def flip_errors(image, ref):
    """{"flip": the mean LDR-FLIP of the image against the reference}: R, G, B clamped to
    [0, 1] as linear values (flip_evaluator encodes them as sRGB, inputsRGB=False), at
    FLIP's default 67 pixels per degree. {"flip": None, "flip_unavailable": why} when the
    flip_evaluator package is not installed."""
    import numpy as np

    try:
        import flip_evaluator
    except ImportError:
        return {"flip": None,
                "flip_unavailable": f"the flip column is NULL: the flip_evaluator module is missing ({FLIP_INSTALL})"}

    def ldr(x):
        return np.ascontiguousarray(np.clip(x[:, :, :3], 0.0, 1.0), dtype=np.float32)
    _, mean, _ = flip_evaluator.evaluate(ldr(ref), ldr(image), "LDR", inputsRGB=False, applyMagma=False)
    return {"flip": float(mean)}


def write_atomically(image, path):
    """Writes the image to a temporary name beside `path`, then renames it: a killed job
    leaves no half-written image under the name."""
    folder, name = os.path.split(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    stem, ext = os.path.splitext(name)
    tmp = os.path.join(folder, f".{stem}.{os.getpid()}.tmp{ext}")
    try:
        image.write(tmp)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def main(argv):
    fd, threads = int(argv[0]), int(argv[1]) if len(argv) > 1 else 0
    sock = socket.socket(fileno=fd)
    os.dup2(2, 1)  # the library's prints go to stderr, never into the socket's protocol
    # The loader's warnings (a -D overriding a param's default, at every scene a sweep
    # loads) would repeat for every job; a scene's warnings stay on Scene.warnings.
    warnings.simplefilter("ignore")
    runner = JobRunner(threads)
    wire.send(sock, {"ready": os.getpid()})
    while True:
        try:
            payload = wire.receive(sock)
        except EOFError:
            return 0  # the driver is done (or gone)
        wire.send(sock, runner.run(payload))


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
