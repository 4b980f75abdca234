"""The gateway to dask.distributed: the Dask backend. `--scheduler ADDRESS` sends the jobs
to a running cluster (any: dask-jobqueue's Slurm or PBS clusters, dask-ssh, a scheduler
started by hand), `--workers N` starts a LocalCluster of N worker processes. Each Dask
worker runs its jobs through a worker process of its own (runner.Runner, as the local
backend does), kept across jobs: it keeps the loaded scenes, and a job that crashes it or
passes its time limit fails alone while the Dask worker goes on."""
import threading
import uuid

from .runner import Runner

_lock = threading.Lock()
_free_runners = []  # per Dask worker process: the idle Runners (one per thread that ran a job)


def run_on_worker(payload, time_limit, threads):
    """The task each job is: runs on a Dask worker."""
    with _lock:
        runner = _free_runners.pop() if _free_runners else Runner(threads)
    try:
        return runner.run(payload, time_limit)
    finally:
        with _lock:
            _free_runners.append(runner)


class DaskBackend:
    def __init__(self, scheduler=None, workers=None, threads=None):
        import distributed

        self.distributed = distributed
        self.cluster = None
        if scheduler:
            self.client = distributed.Client(scheduler)
            where = f"the scheduler at {scheduler}"
        else:
            self.cluster = distributed.LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                                    dashboard_address=None)
            self.client = distributed.Client(self.cluster)
            where = f"a LocalCluster of {workers} worker process{'es' if workers != 1 else ''}"
        self.where = where
        if threads is None:
            from .local_backend import default_jobs
            threads = max(1, default_jobs() // workers) if workers else 0
        self.threads = threads

    def describe(self):
        return f"Dask, {self.where}"

    def results(self, jobs, skip=None):
        """Yields (job, result) as each job finishes. (skip: for the local backend's
        signature; the jobs are all submitted at once here.)"""
        futures = {}
        for job in jobs:
            f = self.client.submit(run_on_worker, job.payload(), job.time_limit, self.threads,
                                   key=f"conetrace-{job.key}-{uuid.uuid4().hex[:8]}", pure=False)
            futures[f] = job
        try:
            for f in self.distributed.as_completed(futures):
                job = futures[f]
                try:
                    result = f.result()
                except Exception as e:  # a Dask worker lost with the job (KilledWorker) and the like
                    result = {"status": "failed", "error": f"{type(e).__name__}: {e}"}
                yield job, result
        finally:
            for f in futures:
                f.release()

    def close(self):
        self.client.close()
        if self.cluster:
            self.cluster.close()
