"""Fixtures for the Python package's tests (tests/python/run runs them in .venv/, where
tools/test installs the package): the conetrace binary the package is compared with."""
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def pytest_addoption(parser):
    parser.addoption("--conetrace", default=os.environ.get("CONETRACE_BIN", str(ROOT / "build/bin/conetrace")),
                     help="path to the conetrace binary the package is compared with")


@pytest.fixture(scope="session")
def cli(request):
    path = Path(request.config.getoption("--conetrace")).resolve()
    if not path.exists():
        pytest.fail(f"conetrace binary not found at {path}")

    def run(*args):
        return subprocess.run([str(path), *map(str, args)], capture_output=True, text=True, timeout=300)
    return run
