"""Every output (-o EXR/PNG, --stats, compare --json) is written whole or not at all: a full
disk exits 1 with a message, leaves the old file untouched and no temporary behind."""
import os
import shutil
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
    if shutil.which("mount") is None:
        pytest.skip("no mount(8) here (tools/test installs it)")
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


# Output paths are input errors found before any work (exit 2), for -o, --stats and
# compare --json alike.

def output_args(option, target, images):
    """The command that writes `target` through `option`."""
    if option == "--json":
        return ["compare", images / "a.exr", images / "b.exr", "--json", target]
    args = ["render", SCENE, "--res", "16x16", "-q", option, target]
    return args


def assert_refused(r, *needles):
    assert r.code == 2, r
    for n in needles:
        assert n in r.err, f"expected {n!r} in stderr\n{r}"


@pytest.mark.parametrize("option,name", [("-o", "x.exr"), ("-o", "x.png"), ("--stats", "s.json"), ("--json", "m.json")])
def test_missing_directory(run, tmp_path, images, option, name):
    r = run(*output_args(option, tmp_path / "missing" / name, images))
    assert_refused(r, f"{option} {tmp_path / 'missing' / name}", "does not exist")
    assert not (tmp_path / "missing").exists()


@pytest.mark.parametrize("option,name", [("-o", "d.exr"), ("--stats", "d.json"), ("--json", "d.json")])
def test_target_is_a_directory(run, tmp_path, images, option, name):
    (tmp_path / name).mkdir()
    r = run(*output_args(option, tmp_path / name, images))
    assert_refused(r, "is a directory")
    assert list((tmp_path / name).iterdir()) == []


@pytest.mark.parametrize("option,name", [("-o", "x.exr"), ("--stats", "s.json"), ("--json", "m.json")])
def test_directory_is_a_file(run, tmp_path, images, option, name):
    (tmp_path / "file").write_text("x")
    r = run(*output_args(option, tmp_path / "file" / name, images))
    assert_refused(r, "is not a directory")


@pytest.mark.parametrize("option", ["--stats", "--json"])
def test_device_is_refused(run, tmp_path, images, option):
    r = run(*output_args(option, "/dev/null", images))
    assert_refused(r, "/dev/null", "not a regular file")
    assert os.path.exists("/dev/null") and not os.path.isfile("/dev/null")


@pytest.fixture
def read_only_dir(tmp_path):
    d = tmp_path / "ro"
    d.mkdir()
    if os.geteuid() != 0:
        d.chmod(0o555)
        yield d
        d.chmod(0o755)
        return
    # Root writes through permission bits: only a read-only mount stops it.
    if shutil.which("mount") is None:
        pytest.skip("no mount(8) here (tools/test installs it)")
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", "ro,size=64k", "tmpfs", str(d)], capture_output=True, text=True)
    if r.returncode != 0:
        pytest.skip(f"cannot mount a read-only tmpfs here: {r.stderr.strip()}")
    yield d
    subprocess.run(["umount", "-l", str(d)], check=False)


@pytest.mark.parametrize("option,name", [("-o", "x.exr"), ("--stats", "s.json"), ("--json", "m.json")])
def test_unwritable_directory(run, read_only_dir, images, option, name):
    r = run(*output_args(option, read_only_dir / name, images))
    assert_refused(r, "is not writable")


@pytest.mark.parametrize("option,ext", [("-o", ".exr"), ("--stats", ".json"), ("--json", ".json")])
def test_name_too_long_for_its_temporary(run, tmp_path, images, option, ext):
    name = "n" * (255 - len(ext)) + ext  # a valid name, 255 bytes: its temporary is longer
    r = run(*output_args(option, tmp_path / name, images))
    assert_refused(r, "too long for its temporary")
    assert temporaries(tmp_path) == []


# No output may be an input or another output.

def test_stats_onto_the_scene(run, tmp_path):
    scene = tmp_path / "scene.json"
    scene.write_bytes(SCENE.read_bytes())
    link = tmp_path / "link.json"
    link.symlink_to(scene)
    for stats in (scene, link, f"{tmp_path}/./scene.json"):
        r = run("render", scene, "--res", "16x16", "-q", "-o", tmp_path / "out.exr", "--stats", stats)
        assert_refused(r, "is the same file as the scene")
        assert scene.read_bytes() == SCENE.read_bytes()
        assert not (tmp_path / "out.exr").exists()


def test_stats_onto_an_image_output(run, tmp_path):
    r = run("render", SCENE, "--res", "16x16", "-q", "-o", tmp_path / "out.exr", "--stats", tmp_path / "out.exr")
    assert_refused(r, "is the same file as -o")
    assert not (tmp_path / "out.exr").exists()


def test_two_equal_outputs(run, tmp_path):
    r = run("render", SCENE, "--res", "16x16", "-q", "-o", "out.exr", "-o", "./out.exr", cwd=tmp_path)
    assert_refused(r, "-o ./out.exr: is the same file as -o out.exr")
    assert not (tmp_path / "out.exr").exists()


def test_output_through_a_symlinked_directory(run, tmp_path):
    (tmp_path / "real").mkdir()
    (tmp_path / "alias").symlink_to(tmp_path / "real")
    r = run("render", SCENE, "--res", "16x16", "-q", "-o", tmp_path / "real" / "out.exr",
            "-o", tmp_path / "alias" / "out.exr")
    assert_refused(r, "is the same file as -o")


def test_output_onto_a_mesh_of_the_scene(run, tmp_path):
    (tmp_path / "pyramid.off").write_bytes((ROOT / "scenes" / "examples" / "pyramid.off").read_bytes())
    (tmp_path / "scene.json").write_text(
        '{"conetrace_scene": 1, "camera": {"from": [0, -5, 1], "at": [0, 0, 0]},'
        ' "lights": [{"type": "point", "position": [-3, -4, 5]}],'
        ' "shapes": [{"type": "mesh", "file": "pyramid.off"}]}')
    before = (tmp_path / "pyramid.off").read_bytes()
    r = run("render", tmp_path / "scene.json", "--res", "16x16", "-q", "-o", tmp_path / "out.exr",
            "--stats", tmp_path / "pyramid.off")
    assert_refused(r, "is the same file as the scene's mesh")
    assert (tmp_path / "pyramid.off").read_bytes() == before
    assert not (tmp_path / "out.exr").exists()


@pytest.mark.parametrize("which", ["a", "b"])
def test_compare_json_onto_an_input(run, tmp_path, images, which):
    a, b = tmp_path / "a.exr", tmp_path / "b.exr"
    a.write_bytes((images / "a.exr").read_bytes())
    b.write_bytes((images / "b.exr").read_bytes())
    target = a if which == "a" else b
    before = target.read_bytes()
    link = tmp_path / "link.json"
    link.symlink_to(target)
    for json_path in (target, link):
        r = run("compare", a, b, "--json", json_path)
        assert_refused(r, f"is the same file as image {which.upper()}")
        assert target.read_bytes() == before
