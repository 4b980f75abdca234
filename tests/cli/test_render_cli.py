"""The render command end to end: outputs, stats JSON, --help, --pixel, determinism."""
import json
import os
import shutil
import struct

import pytest

from conftest import ROOT, SHARED

SCENE = ROOT / "scenes" / "six_spheres.json"


def test_help_documents_every_option(run):
    r = run("render", "--help")
    assert r.code == 0, r
    for opt in ["-o", "--stats", "--res", "--threads", "--coverage", "--hitlist", "--accel", "--mode", "--spp",
                "-D", "--pixel", "--footprint", "--composite", "--no-shadows", "--cylinder-segments", "--deep"]:
        assert opt in r.out, opt


def test_default_scene_renders_with_stats(run, tmp_path):
    stats = tmp_path / "s.json"
    r = run("render", SCENE, "--res", "64x64", "-o", tmp_path / "a.exr", "-o", tmp_path / "a.png", "--stats", stats)
    assert r.code == 0, r
    assert (tmp_path / "a.exr").stat().st_size > 0
    png = (tmp_path / "a.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    w, h = struct.unpack(">II", png[16:24])
    assert (w, h) == (64, 64)
    j = json.loads(stats.read_text())
    for key in ["cones", "candidates", "inout_tests", "coverage_evals", "hits"]:
        assert key in j["counters"], key
    for key in ["load_s", "build_s", "render_s"]:
        assert key in j["time"], key
    assert j["image"]["width"] == 64 and j["image"]["height"] == 64
    # --driver auto renders six large spheres through Warnock: a pixel cone for every pixel
    # but those of background blocks, each handed fewer candidates than brute force's six.
    assert j["driver"]["chosen"] == "warnock", j["driver"]
    primary = j["counters"]["by_kind"]["primary"]
    assert primary["cones"] + j["warnock"]["background_pixels"] == 64 * 64
    assert primary["candidates"] < primary["cones"] * 6
    assert "cones" in r.out  # the summary
    assert not [p for p in tmp_path.iterdir() if ".tmp-" in p.name]


def test_threads_do_not_change_the_image(run, tmp_path):
    a, b = tmp_path / "t1.exr", tmp_path / "t2.exr"
    assert run("render", SCENE, "--res", "48x40", "--threads", "1", "-o", a, "-q").code == 0
    assert run("render", SCENE, "--res", "48x40", "--threads", "2", "-o", b, "-q").code == 0
    r = run("compare", a, b, "--channels", "RGBAZ")
    assert r.code == 0, r
    for line in r.out.splitlines()[1:]:
        assert float(line.split()[3]) == 0.0, r.out


def test_pixel_trace(run, tmp_path):
    r = run("render", SCENE, "--res", "64x64", "--pixel", "32,32")
    assert r.code == 0, r
    assert "hit 0: sphere" in r.out and "six_spheres.json:" in r.out
    assert not list(tmp_path.iterdir())


def test_ray_mode(run, tmp_path):
    stats = tmp_path / "s.json"
    r = run("render", SCENE, "--res", "32x32", "--mode", "ray", "--spp", "4", "-o", tmp_path / "r.exr",
            "--stats", stats, "-q")
    assert r.code == 0, r
    j = json.loads(stats.read_text())
    assert j["counters"]["rays"]["primary"] == 32 * 32 * 4


def test_define_overrides_param(run, tmp_path):
    stats = tmp_path / "s.json"
    r = run("render", SCENE, "-D", "resolution=[24,20]", "-o", tmp_path / "d.exr", "--stats", stats, "-q")
    assert r.code == 0, r
    assert "overrides" in r.err
    j = json.loads(stats.read_text())
    assert (j["image"]["width"], j["image"]["height"]) == (24, 20)


def test_ocio_environment_is_honoured(run, tmp_path):
    cfg = tmp_path / "studio.ocio"
    shutil.copy(ROOT / "shading" / "ocio" / "config.ocio", cfg)
    stats = tmp_path / "s.json"
    r = run("render", SCENE, "--res", "16x16", "-o", tmp_path / "o.png", "--stats", stats, "-q",
            env={"OCIO": str(cfg)})
    assert r.code == 0, r
    assert "$OCIO=" in json.loads(stats.read_text())["image"]["ocio"]
    bad = tmp_path / "bad.ocio"
    bad.write_text("not a config")
    r = run("render", SCENE, "--res", "16x16", "-o", tmp_path / "p.png", "-q", env={"OCIO": str(bad)})
    assert r.code != 0 and "OpenColorIO" in r.err, r
    assert not (tmp_path / "p.png").exists()


@pytest.mark.parametrize("mode", ["cone", "ray"])
def test_checker_example_renders(run, tmp_path, mode):
    r = run("render", ROOT / "scenes" / "examples" / "checker.json", "--res", "64x48", "--mode", mode,
            "-o", tmp_path / "c.exr", "-q")
    assert r.code == 0, r
    assert r.err == "", r


@pytest.mark.parametrize("mode", ["cone", "ray"])
def test_emission_without_lights_is_the_pixel(run, tmp_path, mode):
    scene = tmp_path / "lamp.json"
    scene.write_text('{"conetrace_scene": 1, "camera": {"from": [0, 0, 10], "at": [0, 0, 0], "up": [0, 1, 0],'
                     ' "resolution": [33, 33]}, "materials": {"lamp": {"emission": [0.25, 0.5, 0.75]}},'
                     ' "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 2, "material": "lamp"}]}')
    r = run("render", scene, "--pixel", "16,16", "--mode", mode, *(["--spp", "4"] if mode == "ray" else []))
    assert r.code == 0, r
    assert "result: rgb (0.25, 0.5, 0.75) alpha 1" in r.out, r


@pytest.mark.parametrize("name", ["balls-1", "balls-2", "tetra"])
def test_spd_scenes_render(run, tmp_path, name):
    r = run("render", SHARED / "spd" / f"{name}.nff", "--res", "24x24", "-o", tmp_path / "x.exr", "-q")
    assert r.code == 0, r
