"""Scripted sweeps over scenes and render settings (docs/sweeps.md):

    python -m conetrace.sweep run SPEC [--jobs N | --workers N | --scheduler ADDRESS]
    python -m conetrace.sweep status SPEC
    python -m conetrace.sweep export SPEC --csv F | --parquet F
    python -m conetrace.sweep plot SPEC --x COL --y COL [--hue COL] -o F.png

From Python: load_spec(path) checks a spec, driver.run(path, backend) runs it.
"""
from .spec import load_spec
from .spec_source import SpecError

__all__ = ["SpecError", "load_spec"]
