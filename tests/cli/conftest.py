"""Fixtures for the CLI tests: where the conetrace binary is, and a helper to run it."""
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SHARED = ROOT.parent / "shared"


def pytest_addoption(parser):
    parser.addoption("--conetrace", default=os.environ.get("CONETRACE_BIN", str(ROOT / "build/bin/conetrace")),
                     help="path to the conetrace binary under test")


@pytest.fixture(scope="session")
def conetrace(request):
    path = Path(request.config.getoption("--conetrace")).resolve()
    if not path.exists():
        pytest.fail(f"conetrace binary not found at {path}")
    return path


class Run:
    def __init__(self, proc):
        self.code = proc.returncode
        self.out = proc.stdout
        self.err = proc.stderr

    def __repr__(self):
        return f"exit {self.code}\nstdout:\n{self.out}\nstderr:\n{self.err}"


@pytest.fixture
def run(conetrace):
    def _run(*args, timeout=300, env=None, cwd=None):
        e = dict(os.environ)
        if env:
            e.update(env)
        proc = subprocess.run([str(conetrace), *map(str, args)], capture_output=True, text=True,
                              timeout=timeout, env=e, cwd=cwd, errors="replace")
        return Run(proc)
    return _run
