"""The driver's side of one worker process (worker.py): starts it, sends it a job, waits for
the result up to the job's time limit. A job past its limit, or a worker that dies while
running one (a crash, a kill, out of memory), comes back as a failed result naming why;
the worker is stopped and a new one starts with the next job. Both backends use it: the
local one runs one Runner per core, and each Dask worker keeps one of its own.
"""
import select
import signal
import socket
import subprocess
import sys
import time

from . import wire

START_TIMEOUT_S = 300  # importing the renderer on a loaded machine: generous, never a test's time


def _how_it_ended(returncode):
    if returncode is not None and returncode < 0:
        try:
            return f"killed by {signal.Signals(-returncode).name}"
        except ValueError:
            return f"killed by signal {-returncode}"
    return f"exit status {returncode}"


class WorkerGone(RuntimeError):
    pass


class Runner:
    def __init__(self, threads=0):
        self.threads = threads
        self.proc = None
        self.sock = None
        self.jobs_run = 0

    @property
    def pid(self):
        return self.proc.pid if self.proc else None

    def start(self):
        mine, theirs = socket.socketpair()
        self.proc = subprocess.Popen([sys.executable, "-m", "conetrace.sweep.worker", str(theirs.fileno()),
                                      str(self.threads)], pass_fds=(theirs.fileno(),), stdin=subprocess.DEVNULL,
                                     )
        theirs.close()
        self.sock = mine
        if not select.select([mine], [], [], START_TIMEOUT_S)[0]:
            self.stop()
            raise WorkerGone(f"a worker did not start within {START_TIMEOUT_S} s")
        try:
            wire.receive(mine)
        except (EOFError, OSError):
            code = self.proc.wait()
            self.proc = None
            # A signal here is a kill from outside (the OOM killer, a user), like a death in a job
            verb = "died while starting" if code is not None and code < 0 else "failed to start"
            raise WorkerGone(f"a worker {verb} ({_how_it_ended(code)})") from None
        self.jobs_run = 0

    def stop(self):
        """Ends the worker (killing it if it is in a job)."""
        if self.sock:
            self.sock.close()
            self.sock = None
        if self.proc:
            if self.proc.poll() is None:
                self.proc.kill()
            self.proc.wait()
            self.proc = None

    def run(self, payload, time_limit=None):
        """The job's result dict; "failed" with the reason when it passed `time_limit`
        seconds or the worker died in it."""
        started = time.monotonic()
        if self.proc is None or self.proc.poll() is not None:
            self.stop()
            try:
                self.start()
            except WorkerGone as e:
                return {"status": "failed", "job_s": time.monotonic() - started, "error": str(e)}
        try:
            wire.send(self.sock, payload)
            if not select.select([self.sock], [], [], time_limit)[0]:
                self.stop()
                return {"status": "failed", "job_s": time.monotonic() - started,
                        "error": f"past its time limit of {time_limit:g} s: the worker was stopped"}
            result = wire.receive(self.sock)
        except (EOFError, OSError):
            code = self.proc.wait() if self.proc else None
            self.stop()
            return {"status": "failed", "job_s": time.monotonic() - started,
                    "error": f"the worker running it died ({_how_it_ended(code)})"}
        self.jobs_run += 1
        result["worker"] = f"{socket.gethostname()}:{self.proc.pid}"
        return result
