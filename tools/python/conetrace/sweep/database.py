"""The results of a sweep: an SQLite database, one row per job, its key UNIQUE.

WAL mode, so that readers (`sweep status`, `export`) never block the driver; every write is
one transaction of one INSERT ... ON CONFLICT that keeps a done row as it is, so that two
drivers on one database, or a driver killed at any point, leave each job at most once, and
a failed row is replaced only by the same job run again. A write that finds the database
locked by another process waits (busy timeout), then tries again until it lands: a result
is never dropped.
"""
import datetime
import json
import sqlite3
import sys
import threading
import time

BUSY_TIMEOUT_S = 30
# The columns besides `params`, `counters` and `stats` (JSON): what most queries want.
COLUMNS = [
    ("key", "TEXT PRIMARY KEY"),  # PRIMARY KEY: UNIQUE
    ("spec_index", "INTEGER"),
    ("scene", "TEXT"),
    ("repeat", "INTEGER"),
    ("status", "TEXT NOT NULL CHECK (status IN ('done', 'failed'))"),
    ("error", "TEXT"),
    ("render_s", "REAL"),  # the renderer's own time (stats time.render_s)
    ("load_s", "REAL"),  # loading the scene, 0 where the worker had it loaded
    ("job_s", "REAL"),  # the whole job in its worker: load, render, reference, image
    ("rel_rmse", "REAL"),
    ("mean_abs_error", "REAL"),
    *[(f"{m}_{c}", "REAL") for c in "rgba" for m in ("rel_rmse", "mean_abs_error")],  # per channel
    ("flip", "REAL"),  # mean LDR-FLIP over the image (worker.flip_errors)
    ("cones", "INTEGER"),
    ("candidates", "INTEGER"),
    ("hits", "INTEGER"),
    ("image", "TEXT"),
    ("worker", "TEXT"),  # host:pid
    ("code_version", "TEXT"),
    ("finished_at", "TEXT"),  # UTC, ISO 8601
    ("params", "TEXT"),  # JSON: scene, repeat and every option and define the spec sets
    ("counters", "TEXT"),  # JSON: the stats' counters
    ("stats", "TEXT"),  # JSON: the whole stats dict, as `conetrace render --stats` writes it
]
NAMES = [n for n, _ in COLUMNS]
ERROR_COLUMNS = [n for n in NAMES if n.startswith(("rel_rmse_", "mean_abs_error_"))] + ["flip"]


class Database:
    def __init__(self, path):
        self.path = path
        # One connection, used by the driver's threads in turn (the local backend asks
        # whether a job is still to do just before it runs it).
        self.db = sqlite3.connect(path, timeout=BUSY_TIMEOUT_S, isolation_level=None, check_same_thread=False)
        self.lock = threading.RLock()
        self._retrying(lambda: self._create())

    def _create(self):
        self.db.execute("PRAGMA journal_mode=WAL")
        # A commit survives the process killed at any point (a power loss may take the last
        # rows, which a re-run renders again): no fsync per row, which cost more than a small job.
        self.db.execute("PRAGMA synchronous=NORMAL")
        self.db.execute(f"CREATE TABLE IF NOT EXISTS jobs ({', '.join(f'{n} {t}' for n, t in COLUMNS)})")
        # A database made before a column was added gets it, NULL in its old rows.
        have = {r[1] for r in self.db.execute("PRAGMA table_info(jobs)")}
        for n, t in COLUMNS:
            if n not in have:
                try:
                    self.db.execute(f"ALTER TABLE jobs ADD COLUMN {n} {t}")
                except sqlite3.OperationalError as e:
                    if "duplicate column" not in str(e):  # another driver added it meanwhile
                        raise

    def _retrying(self, work):
        """Runs `work` until it is not refused for a lock (the busy timeout waits first)."""
        warned = False
        while True:
            try:
                with self.lock:
                    return work()
            except sqlite3.OperationalError as e:
                if "locked" not in str(e) and "busy" not in str(e):
                    raise
                if not warned:
                    print(f"{self.path}: the database is locked by another process; waiting", file=sys.stderr)
                    warned = True
                time.sleep(0.5)

    def close(self):
        self.db.close()

    def is_done(self, key):
        """Whether the job's row is done (written by this driver or another one)."""
        row = self._retrying(lambda: self.db.execute("SELECT status FROM jobs WHERE key = ?", (key,)).fetchone())
        return row is not None and row[0] == "done"

    def statuses(self, keys=None):
        """{key: status} of the rows (of the given keys only, if given)."""
        rows = self._retrying(lambda: self.db.execute("SELECT key, status FROM jobs").fetchall())
        out = dict(rows)
        return {k: out[k] for k in keys if k in out} if keys is not None else out

    def record(self, job, result, code_version):
        """Writes the job's row, in one transaction: a new row, or over a failed one; never
        over a done one. True if the row was written."""
        stats = result.get("stats") or {}
        counters = stats.get("counters") or {}
        row = {
            "key": job.key, "spec_index": job.index, "scene": job.scene_label, "repeat": job.repeat,
            "status": result["status"], "error": result.get("error"),
            "render_s": (stats.get("time") or {}).get("render_s"), "load_s": result.get("load_s"),
            "job_s": result.get("job_s"), "rel_rmse": result.get("rel_rmse"),
            "mean_abs_error": result.get("mean_abs_error"),
            **{n: result.get(n) for n in ERROR_COLUMNS},
            "cones": counters.get("cones"), "candidates": counters.get("candidates"), "hits": counters.get("hits"),
            "image": job.image if result["status"] == "done" else None, "worker": result.get("worker"),
            "code_version": code_version,
            "finished_at": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
            "params": json.dumps(job.params), "counters": json.dumps(counters, sort_keys=True),
            "stats": json.dumps(stats, sort_keys=True) if stats else None,
        }
        updates = ", ".join(f"{n} = excluded.{n}" for n in NAMES if n != "key")
        sql = (f"INSERT INTO jobs ({', '.join(NAMES)}) VALUES ({', '.join('?' * len(NAMES))}) "
               f"ON CONFLICT (key) DO UPDATE SET {updates} WHERE jobs.status = 'failed'")

        def write():
            cur = self.db.execute("BEGIN IMMEDIATE")
            try:
                cur = self.db.execute(sql, [row[n] for n in NAMES])
                self.db.execute("COMMIT")
            except BaseException:
                self.db.execute("ROLLBACK")
                raise
            return cur.rowcount == 1
        return self._retrying(write)

    def rows(self, keys=None):
        """Every row as a dict (of the given keys only, if given), in the spec's order."""
        def read():
            cur = self.db.execute(f"SELECT {', '.join(NAMES)} FROM jobs ORDER BY spec_index, key")
            return [dict(zip(NAMES, r)) for r in cur.fetchall()]
        rows = self._retrying(read)
        if keys is not None:
            wanted = set(keys)
            rows = [r for r in rows if r["key"] in wanted]
        return rows
