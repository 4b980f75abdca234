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

    def _reference_rgb(self, payload):
        ref = payload["reference"]

        def make():
            path = ref.get("file")
            if path and os.path.exists(path):
                return wire.load_array(path)
            scene, _ = self._scene(dict(ref, scene_path=payload["scene_path"]))
            rgb = self._render(scene, ref["options"]).rgba[:, :, :3].copy()
            if path:
                wire.save_array(path, rgb)
            return rgb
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
                self._reference_rgb(payload)
                return {"status": "done", "job_s": time.perf_counter() - started}
            scene, loaded = self._scene(payload)
            load_s = time.perf_counter() - started if loaded else 0.0
            t = time.perf_counter()
            image = self._render(scene, payload["options"])
            result = {"status": "done", "stats": image.stats, "load_s": load_s,
                      "render_wall_s": time.perf_counter() - t, "scene_cached": not loaded}
            if payload.get("reference"):
                result.update(errors_against(image.rgba[:, :, :3], self._reference_rgb(payload)))
            if payload.get("image"):
                write_atomically(image, payload["image"])
            result["job_s"] = time.perf_counter() - started
            return result
        except Exception as e:  # the job's own failure: recorded, the worker goes on
            message = str(e) or type(e).__name__
            if not isinstance(e, (ValueError, TypeError, OSError)):
                message = "".join(traceback.format_exception_only(type(e), e)).strip()
            return {"status": "failed", "error": message, "job_s": time.perf_counter() - started}


def errors_against(rgb, ref):
    """Relative RMSE (the RMSE over R, G, B over the reference's mean R, G, B, as the
    benchmarks compute it) and mean absolute error over R, G, B."""
    import numpy as np

    if rgb.shape != ref.shape:
        raise ValueError(f"the image is {rgb.shape[1]}x{rgb.shape[0]} but its reference "
                         f"{ref.shape[1]}x{ref.shape[0]}: the reference must not change the resolution")
    d = rgb.astype(np.float64) - ref
    rmse = float(np.sqrt(np.mean(d * d)))
    mean = float(np.mean(ref))
    return {"rel_rmse": rmse / mean if mean > 0 else float("inf"), "mean_abs_error": float(np.mean(np.abs(d)))}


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
