"""The gateway to pandas (and pyarrow, through pandas' Parquet writer): a sweep's rows as
one flat table, a column per parameter, per counter and per entry of the stats."""
import json

import pandas as pd

from .database import ERROR_COLUMNS, NAMES

_FIRST = ["key", "status", "scene", "repeat"]
_AFTER_PARAMS = ["rel_rmse", "mean_abs_error", *ERROR_COLUMNS, "render_s", "load_s", "job_s", "cones", "candidates",
                 "hits", "error", "image", "worker", "code_version", "finished_at", "spec_index"]


def _cell(value):
    # A list parameter (a -D resolution [64, 64]) as one text cell: 64x64.
    if isinstance(value, list):
        return "x".join(str(_cell(v)) for v in value)
    return value


def flat_table(rows):
    """A DataFrame of the database rows (database.Database.rows): the columns of _FIRST,
    each parameter by the spec's name (footprint, D.resolution), the main columns, then
    the whole stats dict flattened (counters.hits, counters.by_kind.primary.cones,
    time.render_s, settings.accel, accel.kind, scene.spheres, ...)."""
    records, param_names = [], []
    for row in rows:
        params = json.loads(row["params"] or "{}")
        for name in params:
            if name not in param_names and name not in _FIRST:
                param_names.append(name)
        stats = json.loads(row["stats"]) if row["stats"] else {}
        flat = pd.json_normalize(stats, sep=".").to_dict(orient="records")[0] if stats else {}
        record = {n: row[n] for n in NAMES if n not in ("params", "counters", "stats")}
        record.update({k: _cell(v) for k, v in params.items() if k not in _FIRST})
        record.update({k: _cell(v) for k, v in flat.items() if k not in record})
        records.append(record)
    frame = pd.DataFrame.from_records(records)
    if frame.empty:
        return pd.DataFrame(columns=_FIRST + _AFTER_PARAMS)
    first = _FIRST + param_names + _AFTER_PARAMS
    rest = sorted(c for c in frame.columns if c not in first)
    return frame[[c for c in first if c in frame.columns] + rest]


def write_table(frame, path):
    """Writes the table as CSV (.csv) or Parquet (.parquet, through pyarrow)."""
    if str(path).lower().endswith(".parquet"):
        frame.to_parquet(path, engine="pyarrow", index=False)
    else:
        frame.to_csv(path, index=False)
