"""Deep output (--deep, -o NAME.deep.exr): OpenImageIO reads the file as a deep EXR, its own
flattening gives the flat EXR less the background's share, and bad requests (ray mode,
--pixel, unwritable or clashing paths) exit 2 before any work and leave nothing behind."""
import json
import re
import shutil
import subprocess

import pytest

from conftest import ROOT

SIX_SPHERES = ROOT / "scenes" / "six_spheres.json"
ALL_SHAPES = ROOT / "scenes" / "examples" / "all_shapes.json"

needs_oiiotool = pytest.mark.skipif(shutil.which("oiiotool") is None,
                                    reason="no oiiotool here (Debian's openimageio-tools; tools/test installs it)")


def oiiotool(*args):
    r = subprocess.run(["oiiotool", *map(str, args)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r.stdout


def background_of(info):
    """conetrace:background from `oiiotool --info -v`."""
    line = next(l for l in info.splitlines() if "conetrace:background:" in l)
    return [float(v) for v in line.split(":", 2)[2].split(",")]


@needs_oiiotool
def test_oiiotool_reads_a_deep_exr(run, tmp_path):
    r = run("render", SIX_SPHERES, "--res", "64x64", "-q", "-o", tmp_path / "x.exr", "--deep")
    assert r.code == 0, r
    info = oiiotool("--info", "-v", tmp_path / "x.deep.exr")
    assert re.search(r"64 x +64, 6 channel, deep float openexr", info), info
    assert "channel list: R, G, B, A, Z, ZBack" in info, info
    assert background_of(info) == pytest.approx([0.05, 0.07, 0.12]), info
    # The flat image stays flat.
    assert re.search(r"64 x +64, 9 channel, float openexr", oiiotool("--info", tmp_path / "x.exr"))


@needs_oiiotool
@pytest.mark.parametrize("scene,res,extra", [(SIX_SPHERES, "512x512", []), (SIX_SPHERES, "160x160", ["--warnock"]),
                                             (ALL_SHAPES, "160x120", [])])
def test_oiiotool_flattening_is_the_flat_exr_less_the_background(run, tmp_path, scene, res, extra):
    flat, deep = tmp_path / "flat.exr", tmp_path / "flat.deep.exr"
    r = run("render", scene, "--res", res, "-q", "-o", flat, "--deep", *extra)
    assert r.code == 0, r
    bg = ",".join(str(v) for v in background_of(oiiotool("--info", "-v", deep)))
    # OIIO's flattening ("over", front to back) against flat RGB - background * (1 - A).
    oiiotool(deep, "--flatten", "--ch", "R,G,B,A", "-o", tmp_path / "flattened.exr")
    oiiotool(flat, "--ch", "R,G,B", flat, "--ch", "R=A,G=A,B=A", "--mulc", "-1", "--addc", "1", "--mulc", bg,
             "--sub", flat, "--ch", "A", "--chappend", "-o", tmp_path / "expected.exr")
    r = run("compare", tmp_path / "flattened.exr", tmp_path / "expected.exr", "--channels", "RGBA",
            "--json", tmp_path / "c.json")
    assert r.code == 0, r
    channels = json.loads((tmp_path / "c.json").read_text())
    assert set(channels) == {"R", "G", "B", "A"}
    for name, c in channels.items():
        assert c["max_abs"] <= 1e-4, (name, c)
    # The test could fail: without the background's share the colours differ.
    r = run("compare", tmp_path / "flattened.exr", flat, "--channels", "R", "--json", tmp_path / "d.json")
    assert json.loads((tmp_path / "d.json").read_text())["R"]["max_abs"] > 1e-3


def test_deep_output_names(run, tmp_path):
    assert run("render", SIX_SPHERES, "--res", "16x16", "-q", "--deep", cwd=tmp_path).code == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["six_spheres.deep.exr", "six_spheres.exr"]
    for p in tmp_path.iterdir():
        p.unlink()
    assert run("render", SIX_SPHERES, "--res", "16x16", "-q", "--deep", "-o", tmp_path / "v.png").code == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["v.deep.exr", "v.png"]
    for p in tmp_path.iterdir():
        p.unlink()
    # A .deep.exr output is deep without --deep, and --deep adds no second one.
    for extra in ([], ["--deep"]):
        r = run("render", SIX_SPHERES, "--res", "16x16", "-q", "-o", tmp_path / "only.deep.exr",
                "--stats", tmp_path / "s.json", *extra)
        assert r.code == 0, r
        assert sorted(p.name for p in tmp_path.iterdir()) == ["only.deep.exr", "s.json"]
        deep = json.loads((tmp_path / "s.json").read_text())["deep"]
        assert deep["samples"] > 0 and deep["memory_bytes"] >= 24 * deep["samples"], deep


def test_no_deep_section_without_deep_output(run, tmp_path):
    r = run("render", SIX_SPHERES, "--res", "16x16", "-q", "-o", tmp_path / "x.exr", "--stats", tmp_path / "s.json")
    assert r.code == 0, r
    assert "deep" not in json.loads((tmp_path / "s.json").read_text())


@pytest.mark.parametrize("args,message", [
    (["--deep", "--mode", "ray"], "--deep needs --mode cone"),
    (["-o", "{d}/x.deep.exr", "--mode", "ray"], "a .deep.exr output needs --mode cone"),
    (["--deep", "--pixel", "3,3"], "drop --deep"),
    (["-o", "{d}/missing/x.deep.exr"], "does not exist"),
    (["-o", "{d}/x.deep.exr", "-o", "{d}/x.deep.exr"], "give each output its own file"),
    (["--deep", "-o", "{d}/six_spheres.png", "--stats", "{d}/six_spheres.deep.exr"], "give each output its own file"),
])
def test_bad_deep_requests_leave_nothing(run, tmp_path, args, message):
    out = tmp_path / "out"
    out.mkdir()
    r = run("render", SIX_SPHERES, "--res", "16x16", "-q", *[a.format(d=out) for a in args], cwd=tmp_path)
    assert r.code == 2, r
    assert message in r.err, r
    assert list(out.iterdir()) == [] and sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_deep_onto_a_directory_is_refused(run, tmp_path):
    (tmp_path / "x.deep.exr").mkdir()
    r = run("render", SIX_SPHERES, "--res", "16x16", "-q", "-o", tmp_path / "x.exr", "--deep")
    assert r.code == 2, r
    assert "is a directory" in r.err, r
    assert sorted(p.name for p in tmp_path.iterdir()) == ["x.deep.exr"]


def test_full_disk_leaves_no_deep_file(run, tmp_path):
    mnt = tmp_path / "small"
    mnt.mkdir()
    if shutil.which("mount") is None:
        pytest.skip("no mount(8) here (tools/test installs it)")
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", str(mnt)], capture_output=True, text=True)
    if r.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here (needs root): {r.stderr.strip()}")
    try:
        r = run("render", SIX_SPHERES, "--res", "256x256", "-q", "-o", mnt / "x.deep.exr")
        assert r.code == 1, r
        assert "No space left on device" in r.err, r
        assert list(mnt.iterdir()) == []
    finally:
        subprocess.run(["umount", "-l", str(mnt)], check=False)


def test_compare_refuses_a_deep_image(run, tmp_path):
    assert run("render", SIX_SPHERES, "--res", "16x16", "-q", "-o", tmp_path / "x.exr", "--deep").code == 0
    r = run("compare", tmp_path / "x.deep.exr", tmp_path / "x.exr")
    assert r.code == 2, r
    assert "a deep image" in r.err and "--flatten" in r.err, r
