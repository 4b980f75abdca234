"""CLI messages that must not mislead: --pixel with outputs, a misspelled command, the
resolution cap of a scene's own resolution."""
from conftest import ROOT

SCENE = ROOT / "scenes" / "six_spheres.json"

NFF = """v
from 0 -5 0
at 0 0 0
up 0 0 1
angle 40
hither 0.01
resolution 16384 16384
b 0.1 0.1 0.1
l 2 -4 3
f 1 0.5 0.2 0.8 0.2 20 0 1
s 0 0 0 1
"""


def test_pixel_with_an_output_is_refused(run, tmp_path):
    r = run("render", SCENE, "--pixel", "3,3", "-o", tmp_path / "out.exr")
    assert r.code == 2, r
    assert "--pixel" in r.err and "writes no file" in r.err and "drop -o" in r.err, r
    assert list(tmp_path.iterdir()) == []


def test_pixel_with_stats_is_refused(run, tmp_path):
    r = run("render", SCENE, "--pixel", "3,3", "--stats", tmp_path / "s.json")
    assert r.code == 2, r
    assert "drop --stats" in r.err, r
    assert list(tmp_path.iterdir()) == []


def test_pixel_alone_prints_its_trace(run, tmp_path):
    r = run("render", SCENE, "--pixel", "3,3", cwd=tmp_path)
    assert r.code == 0, r
    assert "pixel 3,3" in r.out, r
    assert list(tmp_path.iterdir()) == []


def test_misspelled_command_names_the_nearest(run, tmp_path):
    for typo, meant in (("rendr", "render"), ("rnder", "render"), ("comapre", "compare"), ("Render", "render")):
        r = run(typo, "x.nff", cwd=tmp_path)
        assert r.code == 2, r
        assert f"unknown command '{typo}': did you mean '{meant}'?" in r.err, r
        assert "Did you mean: " not in r.err, r


def test_unrelated_word_still_gets_the_render_hint(run, tmp_path):
    r = run("teapot.nff", cwd=tmp_path)
    assert r.code == 2, r
    assert "render teapot.nff" in r.err and "unknown command" not in r.err, r


def test_resolution_cap_names_the_nff_line(run, tmp_path):
    scene = tmp_path / "huge.nff"
    scene.write_text(NFF)
    r = run("render", scene, "-q", "-o", tmp_path / "out.exr")
    assert r.code == 2, r
    assert f"{scene}:7" in r.err and "exceeds" in r.err and "--res" in r.err, r
    assert not (tmp_path / "out.exr").exists()


def test_resolution_cap_names_the_json_position(run, tmp_path):
    scene = tmp_path / "huge.json"
    scene.write_text('{"conetrace_scene": 1,\n'
                     ' "camera": {"from": [0, -5, 1], "at": [0, 0, 0],\n'
                     '            "resolution": [16384, 16384]},\n'
                     ' "lights": [{"type": "point", "position": [-3, -4, 5]}],\n'
                     ' "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 1}]}\n')
    r = run("render", scene, "-q", "-o", tmp_path / "out.exr")
    assert r.code == 2, r
    assert f"{scene}:3:27" in r.err and "exceeds" in r.err, r


def test_resolution_cap_does_not_apply_under_res(run, tmp_path):
    scene = tmp_path / "huge.nff"
    scene.write_text(NFF)
    r = run("render", scene, "-q", "--res", "16x16", "-o", tmp_path / "out.exr")
    assert r.code == 0, r
