"""tools/sphereflake reproduces SPD's balls databases and writes valid NFF at any depth."""
import subprocess
import sys

import pytest

from conftest import ROOT, SHARED

TOOL = ROOT / "tools" / "sphereflake"


def spheres(path):
    return [tuple(map(float, line.split()[1:])) for line in open(path) if line.startswith("s ")]


@pytest.mark.parametrize("depth,name", [(1, "balls-1"), (2, "balls-2"), (4, "balls")])
def test_reproduces_spd(tmp_path, depth, name):
    out = tmp_path / f"{name}.nff"
    subprocess.run([sys.executable, str(TOOL), str(depth), "-o", str(out)], check=True)
    ours, spd = spheres(out), spheres(SHARED / "spd" / f"{name}.nff")
    assert len(ours) == len(spd)
    worst = max(abs(a - b) for p, q in zip(ours, spd) for a, b in zip(p, q))
    assert worst < 1e-6  # SPD prints 6 significant digits


def test_counts_and_renders(tmp_path, run):
    out = tmp_path / "b3.nff"
    subprocess.run([sys.executable, str(TOOL), "3", "-o", str(out)], check=True)
    assert len(spheres(out)) == 820
    r = run("render", out, "--res", "16x16", "-o", tmp_path / "b3.exr", "-q")
    assert r.code == 0, r


def test_bad_depth(tmp_path):
    p = subprocess.run([sys.executable, str(TOOL), "12", "-o", str(tmp_path / "x.nff")], capture_output=True, text=True)
    assert p.returncode == 2 and "depth" in p.stderr
    assert not list(tmp_path.iterdir())
