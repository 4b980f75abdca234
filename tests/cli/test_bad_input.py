"""Bad input from the command line: exit code 2, a message naming file:line, no output
file (and no temporary file) left behind, no crash."""
import os
import random

import pytest

GOOD_NFF_HEADER = """v
from 0 -5 0
at 0 0 0
up 0 0 1
angle 40
hither 0.01
resolution 16 16
b 0.1 0.1 0.1
l 2 -4 3
f 1 0.5 0.2 0.8 0.2 20 0 1
"""


OUTPUTS = {"out.exr", "out.png", "stats.json"}


def assert_clean_failure(r, tmp_path, *needles):
    assert r.code == 2, r
    assert "Segmentation" not in r.err and "Sanitizer" not in r.err, r
    for n in needles:
        assert n in r.err, f"expected {n!r} in stderr\n{r}"
    leftovers = [p.name for p in tmp_path.iterdir() if p.name in OUTPUTS or ".tmp-" in p.name]
    assert leftovers == [], f"output files were written: {leftovers}"


def render_file(run, tmp_path, name, text, *extra):
    scene = tmp_path / name
    if isinstance(text, bytes):
        scene.write_bytes(text)
    else:
        scene.write_text(text)
    out = tmp_path / "out.exr"
    return run("render", scene, "-o", out, "-o", tmp_path / "out.png", "--stats", tmp_path / "stats.json", "-q",
               *extra), scene


def test_scene_without_a_command_names_render(run, tmp_path):
    scene = tmp_path / "scene.nff"
    scene.write_text(GOOD_NFF_HEADER + "s 0 0 0 1\n")
    r = run(scene, "-o", tmp_path / "out.exr")
    assert_clean_failure(r, tmp_path, "Did you mean:", f"render {scene}")


def test_flag_without_a_command_gets_no_render_hint(run):
    r = run("--res", "64x64")
    assert r.code == 2, r
    assert "Did you mean" not in r.err, r


def test_missing_file(run, tmp_path):
    r = run("render", tmp_path / "nope.nff", "-o", tmp_path / "out.exr")
    assert_clean_failure(r, tmp_path, "nope.nff")


def test_truncated_nff(run, tmp_path):
    r, scene = render_file(run, tmp_path, "trunc.nff", GOOD_NFF_HEADER + "p 4\n0 0 0\n1 0 0\n")
    # Where the file ends, and where the unfinished polygon started.
    assert_clean_failure(r, tmp_path, f"{scene}:13", "started at line 11")


@pytest.mark.parametrize("radius", ["nan", "NaN", "inf", "-inf", "1e999"])
def test_non_finite_radius(run, tmp_path, radius):
    r, scene = render_file(run, tmp_path, "bad.nff", GOOD_NFF_HEADER + f"s 0 0 0 {radius}\n")
    assert_clean_failure(r, tmp_path, f"{scene}:11")


def test_nan_coordinate(run, tmp_path):
    r, scene = render_file(run, tmp_path, "bad.nff", GOOD_NFF_HEADER + "s 0 nan 0 1\n")
    assert_clean_failure(r, tmp_path, f"{scene}:11")


def test_zero_radius(run, tmp_path):
    r, scene = render_file(run, tmp_path, "zero.nff", GOOD_NFF_HEADER + "s 0 0 0 0\n")
    assert_clean_failure(r, tmp_path, f"{scene}:11", "radius")


def test_negative_radius_is_valid(run, tmp_path):
    r, scene = render_file(run, tmp_path, "inside.nff", GOOD_NFF_HEADER + "s 0 0 0 -1\n")
    assert r.code == 0, r
    assert (tmp_path / "out.exr").exists() and (tmp_path / "out.png").exists()


def test_unknown_nff_entity(run, tmp_path):
    r, scene = render_file(run, tmp_path, "unknown.nff", GOOD_NFF_HEADER + "q 1 2 3\n")
    assert_clean_failure(r, tmp_path, f"{scene}:11", "pp")


def test_unknown_json_key(run, tmp_path):
    text = '{\n  "conetrace_scene": 1,\n  "camera": {"from": [0, -5, 0], "at": [0, 0, 0], "fov": 40},\n  "shapes": []\n}\n'
    r, scene = render_file(run, tmp_path, "unknown.json", text)
    assert_clean_failure(r, tmp_path, f"{scene}:3:", "fov_deg")


def test_json_syntax_error(run, tmp_path):
    text = '{\n  "conetrace_scene": 1,\n  "shapes": [\n    {"type": "sphere", "center": [0, 0, 0] "radius": 1}\n  ]\n}\n'
    r, scene = render_file(run, tmp_path, "syntax.json", text)
    assert_clean_failure(r, tmp_path, f"{scene}:4:")


@pytest.mark.parametrize("suffix", [".nff", ".json", ".obj", ".ply", ".off"])
def test_binary_garbage(run, tmp_path, suffix):
    rng = random.Random(1234)
    data = bytes(rng.randrange(256) for _ in range(4096))
    r, scene = render_file(run, tmp_path, "garbage" + suffix, data)
    assert_clean_failure(r, tmp_path, str(scene))
    assert len(r.err) < 4000, "the error must not dump the garbage"


def test_empty_file(run, tmp_path):
    r, scene = render_file(run, tmp_path, "empty.json", "")
    assert_clean_failure(r, tmp_path, str(scene))


def test_absurd_nff_resolution(run, tmp_path):
    text = GOOD_NFF_HEADER.replace("resolution 16 16", "resolution 1000000 1000000") + "s 0 0 0 1\n"
    r, scene = render_file(run, tmp_path, "huge.nff", text)
    assert_clean_failure(r, tmp_path, f"{scene}:7")


@pytest.mark.parametrize("res", ["0x0", "100000x100000", "16384x16384", "abc", "16x", "-4x4", "12x12x"])
def test_absurd_cli_resolution(run, tmp_path, res):
    r, _ = render_file(run, tmp_path, "ok.nff", GOOD_NFF_HEADER + "s 0 0 0 1\n", "--res", res)
    assert_clean_failure(r, tmp_path, "--res")


@pytest.mark.parametrize("args", [["--hitlist", "0"], ["--hitlist", "65"], ["--coverage", "fast"],
                                  ["--threads", "-1"], ["--spp", "4"], ["--mode", "beam"],
                                  ["--pixel", "99,0"], ["--pixel", "a,b"], ["--accel", "kd"],
                                  ["-D", "noequals"]])
def test_bad_options(run, tmp_path, args):
    r, _ = render_file(run, tmp_path, "ok.nff", GOOD_NFF_HEADER + "s 0 0 0 1\n", *args)
    assert r.code == 2, r
    leftovers = [p.name for p in tmp_path.iterdir() if p.suffix in (".exr", ".png") or ".tmp-" in p.name]
    assert leftovers == []


def test_output_directory_missing(run, tmp_path):
    scene = tmp_path / "ok.nff"
    scene.write_text(GOOD_NFF_HEADER + "s 0 0 0 1\n")
    r = run("render", scene, "-o", tmp_path / "no" / "such" / "dir" / "out.exr")
    assert r.code == 2, r
    assert "does not exist" in r.err


def test_output_extension(run, tmp_path):
    scene = tmp_path / "ok.nff"
    scene.write_text(GOOD_NFF_HEADER + "s 0 0 0 1\n")
    r = run("render", scene, "-o", tmp_path / "out.tiff")
    assert r.code == 2 and ".exr or .png" in r.err, r


def test_existing_output_survives_failure(run, tmp_path):
    """Nothing a user made is lost: a failing run leaves an existing image untouched."""
    out = tmp_path / "keep.exr"
    out.write_bytes(b"precious")
    scene = tmp_path / "bad.nff"
    scene.write_text(GOOD_NFF_HEADER + "s 0 0 0 0\n")
    r = run("render", scene, "-o", out)
    assert r.code == 2, r
    assert out.read_bytes() == b"precious"


def test_unknown_define(run, tmp_path):
    scene = tmp_path / "ok.nff"
    scene.write_text(GOOD_NFF_HEADER + "s 0 0 0 1\n")
    r = run("render", scene, "-D", "radius=2", "-o", tmp_path / "out.exr")
    assert r.code == 2, r


MATERIAL_SCENE = """{{
  "conetrace_scene": 1,
  "camera": {{"from": [0, -5, 1], "at": [0, 0, 0], "resolution": [16, 16]}},
  "materials": {{"m": {material}}},
  "shapes": [
    {shape}
  ]
}}
"""
PLANE = '{{"type": "plane", "point": [0, 0, 0], "normal": [0, 0, 1], "material": "m"}}'
SPHERE = '{{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m"}}'


@pytest.mark.parametrize("material,shape,where,message", [
    ('{"emission": [1, 1]}', PLANE, "4:35", "expected an array of 3 numbers for the material 'm' emission"),
    ('{"emission": [0, -1, 0]}', PLANE, "4:35", "the material 'm' emission [0, -1, 0] is out of range"),
    ('{"texture": {"type": "wood", "colors": [[1, 1, 1], [0, 0, 0]]}}', PLANE, "4:43",
     "unknown texture type the string 'wood'"),
    ('{"texture": {"type": "checker", "colors": [[1, 1, 1], [0, 0, 0]], "size": -2}}', PLANE, "4:96",
     "texture size must be > 0"),
    ('{"texture": {"type": "checker", "colors": [[1, 1, 1, 1], [0, 0, 0]]}}', PLANE, "4:65",
     "texture colors[0], got an array of 4"),
    ('{"texture": {"type": "checker", "colors": [[1, 1, 1], [0, 0, 0]]}}', SPHERE, "6:70",
     "checker needs a plane or polygon"),
])
def test_bad_material(run, tmp_path, material, shape, where, message):
    text = MATERIAL_SCENE.format(material=material, shape=shape.format())
    r, scene = render_file(run, tmp_path, "material.json", text)
    assert_clean_failure(r, tmp_path, f"{scene}:{where}:", message)
