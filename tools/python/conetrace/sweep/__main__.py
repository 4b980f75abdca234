"""python -m conetrace.sweep {run,status,export,plot,speedup} SPEC: see docs/sweeps.md."""
import argparse
import os
import sys

from .spec_source import SpecError

EPILOG = "The spec's schema: docs/sweeps.md."


def _positive_int(text):
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a positive integer, not '{text}'") from None
    if v <= 0:
        raise argparse.ArgumentTypeError(f"expected a positive integer, not '{text}'")
    return v


def _positive_float(text):
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number of seconds, not '{text}'") from None
    if not v > 0:
        raise argparse.ArgumentTypeError(f"expected a positive number of seconds, not '{text}'")
    return v


def _parser():
    p = argparse.ArgumentParser(prog="python -m conetrace.sweep", description="Scripted sweeps over scenes and "
                                "render settings: one row per job in an SQLite database, resumable.", epilog=EPILOG)
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")

    def command(name, help_text):
        c = sub.add_parser(name, help=help_text, description=help_text, epilog=EPILOG)
        c.add_argument("spec", metavar="SPEC", help="the sweep's spec (.yaml or .json)")
        c.add_argument("--db", metavar="PATH", help="the results database (default: SPEC.sqlite beside the spec)")
        return c

    r = command("run", "Run the spec's jobs that its database does not hold as done.")
    r.add_argument("--jobs", "-j", type=_positive_int, metavar="N",
                   help="local backend: worker processes (default: the cores)")
    r.add_argument("--scheduler", metavar="ADDRESS", help="Dask backend: the scheduler of a running cluster "
                   "(tcp://host:8786)")
    r.add_argument("--workers", type=_positive_int, metavar="N",
                   help="Dask backend: start a LocalCluster of N worker processes")
    r.add_argument("--threads", type=int, metavar="N", help="render threads of a job whose spec does not set "
                   "threads (default: the cores shared out among the local workers; 0 = every core)")
    r.add_argument("--time-limit", type=_positive_float, metavar="SECONDS",
                   help="fail a job that runs longer (overrides the spec's time_limit)")
    r.add_argument("--retry-failed", action="store_true", help="run the failed jobs again")
    r.add_argument("--no-progress", action="store_true", help="no progress bar")

    command("status", "Count the spec's jobs done, failed and pending.")

    e = command("export", "Write the spec's rows as one flat table.")
    e.add_argument("--csv", metavar="FILE", help="write CSV")
    e.add_argument("--parquet", metavar="FILE", help="write Parquet")
    e.add_argument("--all", action="store_true", help="every row of the database, not only the spec's jobs")

    pl = command("plot", "Plot one column of the table against another (done jobs, repeats averaged); with "
                 "--pareto, error against time per scene with the Pareto front.")
    pl.add_argument("--x", metavar="COL", help="the column on the x axis (--pareto: time, default render_s)")
    pl.add_argument("--y", metavar="COL", help="the column on the y axis (--pareto: error, default rel_rmse)")
    pl.add_argument("--pareto", action="store_true", help="error (--y) against time (--x), log-log, a panel per "
                    "scene: each configuration's repeats averaged, ray mode's spp as a line, the Pareto front "
                    "(lower time and lower error) drawn and its points ringed")
    pl.add_argument("--hue", metavar="COL", help="one line per value of this column")
    pl.add_argument("--logx", action="store_true", help="logarithmic x axis")
    pl.add_argument("--logy", action="store_true", help="logarithmic y axis")
    pl.add_argument("--title", help="the plot's title")
    pl.add_argument("-o", "--output", required=True, metavar="FILE", help="the plot (.png or .svg)")

    sp = command("speedup", "Equal-error speedup per scene as a markdown table: each cone-mode configuration's "
                 "time against ray mode's time at its error (log-log between the bracketing spps).")
    sp.add_argument("--error", default="rel_rmse", metavar="COL",
                    help="the error column (default rel_rmse; also mean_abs_error, flip, rel_rmse_a, ...)")
    sp.add_argument("-o", "--output", metavar="FILE", help="write the table to FILE too")
    return p


def _backend(a):
    if a.scheduler and a.workers:
        raise SystemExit("error: give --scheduler or --workers, not both")
    if (a.scheduler or a.workers) and a.jobs:
        raise SystemExit("error: --jobs is for the local backend; with Dask, --workers N")
    if a.scheduler or a.workers:
        from .dask_backend import DaskBackend
        return DaskBackend(scheduler=a.scheduler, workers=a.workers, threads=a.threads)
    from .local_backend import LocalBackend
    return LocalBackend(jobs=a.jobs, threads=a.threads)


def _table(a):
    from . import driver
    from .database import Database
    from .table import flat_table

    _, jobs, db_path = driver.plan(a.spec, a.db)
    if not os.path.exists(db_path):
        raise SystemExit(f"error: no database {db_path}: run the sweep first")
    db = Database(db_path)
    try:
        return flat_table(db.rows(None if getattr(a, "all", False) else [j.key for j in jobs]))
    finally:
        db.close()


def _check_columns(frame, columns):
    for col in filter(None, columns):
        if col not in frame.columns:
            import difflib
            close = difflib.get_close_matches(col, list(frame.columns), n=1)
            hint = f" (did you mean '{close[0]}'?)" if close else ""
            raise SystemExit(f"error: no column '{col}'{hint}; `export --csv` lists them")


def main(argv=None):
    a = _parser().parse_args(argv)
    try:
        if a.command == "run":
            from . import driver
            driver.plan(a.spec, a.db)  # the spec checked in full before a worker starts
            backend = _backend(a)
            try:
                s = driver.run(a.spec, backend, a.db, retry_failed=a.retry_failed, time_limit=a.time_limit,
                               show_progress=not a.no_progress)
            finally:
                backend.close()
            print(f"{s['done']} done, {s['failed']} failed, {s['pending']} pending of {s['jobs']} jobs")
            return 0 if s["done"] == s["jobs"] else 1
        if a.command == "status":
            from . import driver
            s = driver.status(a.spec, a.db)
            print(f"{s['jobs']} jobs: {s['done']} done, {s['failed']} failed, {s['pending']} pending"
                  + (f" ({s['other']} rows of jobs the spec no longer has)" if s["other"] else ""))
            return 0
        if a.command == "export":
            if not a.csv and not a.parquet:
                raise SystemExit("error: give --csv FILE and/or --parquet FILE")
            from .table import write_table
            frame = _table(a)
            for path in filter(None, (a.csv, a.parquet)):
                write_table(frame, path)
                print(f"{path}: {len(frame)} rows, {len(frame.columns)} columns")
            return 0
        if a.command == "plot":
            if os.path.splitext(a.output)[1].lower() not in (".png", ".svg"):
                raise SystemExit("error: the plot must end in .png or .svg")
            if a.pareto:
                a.x, a.y = a.x or "render_s", a.y or "rel_rmse"
            elif not a.x or not a.y:
                raise SystemExit("error: give --x COL and --y COL (or --pareto)")
            frame = _table(a)
            _check_columns(frame, (a.x, a.y, a.hue))
            if a.pareto:
                from .plot import plot_pareto
                from .trade import configurations
                plot_pareto(configurations(frame, error=a.y, time=a.x), a.output, x_label=a.x, y_label=a.y,
                            title=a.title)
                print(f"{a.output}: {a.y} against {a.x} per scene, with the Pareto front")
                return 0
            from .plot import plot_table
            plot_table(frame, a.x, a.y, a.output, hue=a.hue, logx=a.logx, logy=a.logy, title=a.title)
            print(f"{a.output}: {a.y} against {a.x}" + (f" by {a.hue}" if a.hue else ""))
            return 0
        if a.command == "speedup":
            frame = _table(a)
            _check_columns(frame, (a.error,))
            from .trade import configurations, speedup_markdown
            text = speedup_markdown(configurations(frame, error=a.error), error=a.error)
            print(text)
            if a.output:
                with open(a.output, "w", encoding="utf-8") as f:
                    f.write(text + "\n")
            return 0
    except SpecError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("interrupted: the rows written so far are kept; run again to resume", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
