"""Every output (-o EXR/PNG, --stats, compare --json) is written whole or not at all: a full
disk exits 1 with a message, leaves the old file untouched and no temporary behind."""
import os
import subprocess

import pytest

from conftest import ROOT

SCENE = ROOT / "scenes" / "six_spheres.json"


def temporaries(directory):
    return sorted(p.name for p in directory.iterdir() if ".tmp-" in p.name)


@pytest.fixture
def tiny_tmpfs(tmp_path):
    """A 1 MiB tmpfs, to be filled up by the test."""
    mnt = tmp_path / "small"
    mnt.mkdir()
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=1m", "tmpfs", str(mnt)], capture_output=True, text=True)
    if r.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here (needs root): {r.stderr.strip()}")
    yield mnt
    subprocess.run(["umount", "-l", str(mnt)], check=False)


def fill(directory):
    """Fills the file system of `directory` to the last byte."""
    fd = os.open(directory / "filler", os.O_WRONLY | os.O_CREAT)
    for chunk in (65536, 4096, 1):
        try:
            while True:
                os.write(fd, b"\0" * chunk)
        except OSError:
            pass
    os.close(fd)


@pytest.fixture(scope="module")
def images(tmp_path_factory, conetrace):
    """Two small renders (EXR and PNG) to compare and to use as old outputs."""
    d = tmp_path_factory.mktemp("images")
    for name, extra in (("a", []), ("b", ["--no-shadows"])):
        r = subprocess.run([str(conetrace), "render", str(SCENE), "--res", "32x32", "-q", "-o", str(d / f"{name}.exr"),
                            "-o", str(d / f"{name}.png"), *extra], capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
    return d


@pytest.mark.parametrize("option,name", [("-o", "out.png"), ("-o", "out.exr"), ("--stats", "stats.json")])
def test_full_disk_keeps_the_old_output(run, tiny_tmpfs, images, option, name):
    target = tiny_tmpfs / name
    old = b"the old file, which must survive"
    target.write_bytes(old)
    fill(tiny_tmpfs)
    args = ["render", SCENE, "--res", "256x256", "-q", option, target]
    if option == "--stats":
        args += ["-o", tiny_tmpfs / "image.png"]
    r = run(*args)
    assert r.code == 1, r
    assert "No space left on device" in r.err, r
    assert target.read_bytes() == old
    assert temporaries(tiny_tmpfs) == [], r


def test_full_disk_fails_compare_json(run, tiny_tmpfs, images):
    target = tiny_tmpfs / "metrics.json"
    target.write_bytes(b"old")
    fill(tiny_tmpfs)
    r = run("compare", images / "a.exr", images / "b.exr", "--json", target)
    assert r.code == 1, r
    assert "No space left on device" in r.err, r
    assert target.read_bytes() == b"old"
    assert temporaries(tiny_tmpfs) == []


def test_outputs_replace_old_files_whole(run, tmp_path, images):
    for name in ("out.exr", "out.png", "stats.json", "metrics.json"):
        (tmp_path / name).write_text("old")
    r = run("render", SCENE, "--res", "32x32", "-q", "-o", tmp_path / "out.exr", "-o", tmp_path / "out.png",
            "--stats", tmp_path / "stats.json")
    assert r.code == 0, r
    r = run("compare", images / "a.exr", images / "b.exr", "--json", tmp_path / "metrics.json")
    assert r.code == 0, r
    assert (tmp_path / "out.exr").read_bytes()[:4] == b"\x76\x2f\x31\x01"
    assert (tmp_path / "out.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert (tmp_path / "stats.json").read_text().startswith("{")
    assert (tmp_path / "metrics.json").read_text().startswith("{")
    assert temporaries(tmp_path) == []

