"""The local backend (the default): one long-lived worker process per slot (--jobs N, the
cores by default), each fed the next job as it finishes one, so that a worker keeps the
scenes it loaded across the jobs it runs."""
import os
import queue
import threading

from .runner import Runner


def default_jobs():
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1


class LocalBackend:
    def __init__(self, jobs=None, threads=None):
        self.jobs = jobs or default_jobs()
        # Render threads for a job whose spec does not set them: the cores shared out.
        self.threads = threads if threads is not None else max(1, default_jobs() // self.jobs)
        self.runners = []

    def describe(self):
        return f"local, {self.jobs} worker process{'es' if self.jobs != 1 else ''}"

    def results(self, jobs, skip=None):
        """Yields (job, result) as each job finishes, in the order they finish; (job, None)
        for a job that skip(job) says is no longer to run (another driver did it)."""
        todo, done = queue.Queue(), queue.Queue()
        for job in jobs:
            todo.put(job)

        def work(runner):
            try:
                while True:
                    try:
                        job = todo.get_nowait()
                    except queue.Empty:
                        return
                    if skip is not None and skip(job):
                        done.put((job, None))
                        continue
                    try:
                        result = runner.run(job.payload(), job.time_limit)
                    except Exception as e:  # the runner's own failure: the job fails, not the sweep
                        runner.stop()
                        result = {"status": "failed", "error": f"the worker failed: {e}"}
                    done.put((job, result))
            except BaseException:
                runner.stop()
                raise

        # The workers (and the scenes they hold) last from one call to the next: the
        # references, then the jobs.
        while len(self.runners) < min(self.jobs, len(jobs)):
            self.runners.append(Runner(self.threads))
        threads = [threading.Thread(target=work, args=(r,), daemon=True) for r in self.runners[:len(jobs)]]
        for t in threads:
            t.start()
        try:
            for _ in range(len(jobs)):
                yield done.get()
        except BaseException:
            self.close()
            raise

    def close(self):
        for r in self.runners:
            r.stop()
