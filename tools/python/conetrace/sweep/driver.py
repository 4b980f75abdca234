"""Runs a sweep: checks the spec in full, expands its jobs, skips those its database holds
as done (and failed ones unless asked to retry them), renders the references the rest
need, then runs the jobs on a backend and writes each row as its job finishes."""
import os
import sys
import time

from .database import Database
from .jobs import FrameChunk, code_version, expand, frame_chunks
from .progress import Progress
from .scene_generators import make
from .spec import load_spec


def default_db(spec_path):
    """SPEC.sqlite beside the spec (its extension replaced)."""
    return os.path.splitext(os.path.abspath(spec_path))[0] + ".sqlite"


def refs_folder(db_path):
    """Where the reference images are cached: DB.refs/ beside the database."""
    return os.path.splitext(os.path.abspath(db_path))[0] + ".refs"


def scenes_folder(db_path):
    """Where generated scenes are made: DB.scenes/ beside the database."""
    return os.path.splitext(os.path.abspath(db_path))[0] + ".scenes"


def plan(spec_path, db_path=None):
    """(spec, jobs of distinct keys in the spec's order, database path)."""
    spec = load_spec(spec_path)
    db_path = db_path or default_db(spec_path)
    jobs, seen = [], set()
    for job in expand(spec, refs_folder(db_path), scenes_folder(db_path)):
        if job.key not in seen:  # an axis listing a value twice, or a default given explicitly
            seen.add(job.key)
            jobs.append(job)
    return spec, jobs, db_path


class _ReferenceJob:
    """Renders one reference image into its cache file (before the jobs that need it)."""

    def __init__(self, job):
        self.key = job.reference["key"]
        self.time_limit = None  # a reference is the slow render by design
        self._payload = dict(job.reference, reference_only=True, scene_path=job.scene_path,
                             reference=job.reference)

    def payload(self):
        return self._payload


def _generate(todo, out):
    """Makes the generated scenes the jobs need that are not made yet: {scene path: error}
    of those whose program failed."""
    failed, made = {}, set()
    for job in todo:
        if job.generator is None or job.scene_path in made or job.scene_path in failed:
            continue
        if not os.path.exists(job.scene_path):
            print(f"generating {job.scene_label}", file=out)
        try:
            make(job.generator, job.generator_values, os.path.dirname(job.scene_path))
            made.add(job.scene_path)
        except (OSError, RuntimeError, ValueError) as e:
            failed[job.scene_path] = str(e)
    return failed


def _references(todo, backend, show_progress, out):
    """Renders the references the jobs need that are not cached yet: {reference key:
    error} of those that failed."""
    wanted = {}
    for job in todo:
        ref = job.reference
        if ref and ref["key"] not in wanted and not os.path.exists(ref["file"]):
            wanted[ref["key"]] = _ReferenceJob(job)
    if not wanted:
        return {}
    print(f"rendering {len(wanted)} reference image{'s' if len(wanted) != 1 else ''}", file=out)
    failed = {}
    bar = Progress(len(wanted), show_progress)
    try:
        for ref_job, result in backend.results(list(wanted.values())):
            if result["status"] != "done":
                failed[ref_job.key] = result.get("error")
            bar.finished(result["status"])
    finally:
        bar.close()
    return failed


def run(spec_path, backend, db_path=None, retry_failed=False, time_limit=None, show_progress=True, out=sys.stdout):
    """Runs the spec's jobs not done yet on `backend`. Returns {"done": N, "failed": N,
    "ran": N} over the spec's jobs at the end."""
    spec, jobs, db_path = plan(spec_path, db_path)
    if time_limit is not None:
        for job in jobs:
            job.time_limit = time_limit
    db = Database(db_path)
    try:
        statuses = db.statuses([j.key for j in jobs])
        todo = [j for j in jobs if j.key not in statuses or (retry_failed and statuses[j.key] == "failed")]
        done = sum(1 for s in statuses.values() if s == "done")
        kept = sum(1 for s in statuses.values() if s == "failed") if not retry_failed else 0
        print(f"{spec_path}: {len(jobs)} jobs: {done} done, {kept} failed kept"
              f"{' (--retry-failed runs them again)' if kept else ''}, {len(todo)} to run"
              + (f" ({backend.describe()})" if todo else ""), file=out)
        if not todo:
            return _summary(db, jobs, 0)
        _make_image_folders(spec, todo)
        version = code_version()
        scene_errors = _generate(todo, out)
        for job in [j for j in todo if j.scene_path in scene_errors]:
            db.record(job, {"status": "failed", "error": f"its scene's generator failed: {scene_errors[job.scene_path]}"},
                      version)
        todo = [j for j in todo if j.scene_path not in scene_errors]
        ref_errors = _references(todo, backend, show_progress, out)
        bar = Progress(len(todo), show_progress)
        try:
            runnable = []
            for job in todo:
                error = ref_errors.get(job.reference["key"]) if job.reference else None
                if job.reference and job.reference["key"] in ref_errors:
                    result = {"status": "failed", "error": f"its reference failed: {error}"}
                    db.record(job, result, version)
                    bar.finished("failed")
                else:
                    runnable.append(job)
            tasks = frame_chunks(runnable, spec.frames.chunk) if spec.frames else runnable
            started = time.perf_counter()
            said = set()  # what a worker said once of the jobs' errors (flip_evaluator missing)
            # A job another driver on this database finished meanwhile is not run again.
            for task, task_result in backend.results(tasks, skip=lambda task: _all_done(db, task)):
                for job, result in _per_job(task, task_result):
                    if result is None:
                        bar.finished("done")
                        continue
                    db.record(job, result, version)
                    bar.finished(result["status"])
                    note = result.get("flip_unavailable")
                    if note and note not in said:
                        said.add(note)
                        bar.write(note)
                    if result["status"] != "done":
                        bar.write(f"failed: job {job.index} ({_describe(job)}): {result.get('error')}")
            wall = time.perf_counter() - started
        finally:
            bar.close()
        summary = _summary(db, jobs, len(todo))
        if spec.frames and runnable:
            summary["frames_per_second"] = len(runnable) / wall if wall > 0 else float("inf")
            print(f"{len(runnable)} frames in {wall:.2f} s: {summary['frames_per_second']:.2f} frames per second",
                  file=out)
        return summary
    finally:
        db.close()


def _make_image_folders(spec, todo):
    """Makes the folders the images go to, before any job runs: a folder that cannot be
    made or written is the spec's error, not every job's."""
    from .spec_source import SpecError

    for folder in sorted({os.path.dirname(j.image) for j in todo if j.image}):
        try:
            os.makedirs(folder, exist_ok=True)
        except OSError as e:
            raise SpecError(f"{spec.path}: images: cannot make the folder {folder}: {e.strerror}") from None
        if not os.access(folder, os.W_OK | os.X_OK):
            raise SpecError(f"{spec.path}: images: the folder {folder} is not writable")


def _all_done(db, task):
    if isinstance(task, FrameChunk):
        return all(db.is_done(j.key) for j in task.jobs)
    return db.is_done(task.key)


def _per_job(task, result):
    """(job, result) for each job of a task: a chunk of frames answers for each frame (a
    chunk that failed as a whole, its worker dead or past its limit, fails every frame)."""
    if not isinstance(task, FrameChunk):
        return [(task, result)]
    if result is None:
        return [(j, None) for j in task.jobs]
    frames = result.get("frames")
    if frames is None:
        return [(j, dict(result)) for j in task.jobs]
    return [(j, dict(r, worker=result.get("worker"))) for j, r in zip(task.jobs, frames)]


def _describe(job):
    return ", ".join(f"{k}={v}" for k, v in job.params.items())


def _summary(db, jobs, ran):
    statuses = db.statuses([j.key for j in jobs])
    return {"jobs": len(jobs), "done": sum(1 for s in statuses.values() if s == "done"),
            "failed": sum(1 for s in statuses.values() if s == "failed"), "pending": len(jobs) - len(statuses),
            "ran": ran}


def status(spec_path, db_path=None):
    """{"jobs", "done", "failed", "pending", "other"}: the spec's jobs by their state in
    the database; "other" counts rows of jobs the spec no longer has (another code
    version, a changed scene or spec)."""
    spec, jobs, db_path = plan(spec_path, db_path)
    if not os.path.exists(db_path):
        return {"jobs": len(jobs), "done": 0, "failed": 0, "pending": len(jobs), "other": 0}
    db = Database(db_path)
    try:
        all_rows = db.statuses()
        s = _summary(db, jobs, 0)
        s.pop("ran")
        keys = {j.key for j in jobs}
        s["other"] = sum(1 for k in all_rows if k not in keys)
        return s
    finally:
        db.close()
