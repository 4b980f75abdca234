"""Huge values: beyond the documented range (scenes/FORMAT.md,
"Numeric ranges") a scene is an error at file:line with every --accel, never an abort inside
Embree; at the edge of the range every --accel renders, and cone and ray mode agree."""
import json
import math

import pytest

from test_bad_input import GOOD_NFF_HEADER, assert_clean_failure, render_file

ACCELS = ["brute", "embree-box", "embree-fatray", "auto"]
TWENTY = "".join(f"s {i % 5 - 2} {i // 5} 0 0.3\n" for i in range(20))  # lines 11-30


@pytest.mark.parametrize("accel", ACCELS)
@pytest.mark.parametrize("shadows", [True, False])
@pytest.mark.parametrize("huge,what", [("s 0 5 0 1e39", "radius 1e+39"), ("s 1e300 0 0 1", "x = 1e+300"),
                                       ("s 0 5 0 1e19", "radius 1e+19"),
                                       ("p 3\n1e300 0 0\n0 1 0\n0 0 1", "x = 1e+300")])
def test_beyond_float_range_is_an_error_not_an_abort(run, tmp_path, accel, shadows, huge, what):
    # Each of these aborted (SIGABRT inside Embree) with some --accel before.
    extra = ["--accel", accel] + ([] if shadows else ["--no-shadows"])
    r, scene = render_file(run, tmp_path, "huge.nff", GOOD_NFF_HEADER + TWENTY + huge + "\n", *extra)
    assert_clean_failure(r, tmp_path, f"{scene}:31:", what, "Embree works in float", "1e15")


@pytest.mark.parametrize("value", ["b 1e308 0 0", "f 1 1e308 1 1 0 1 0 1", "l 0 0 5 1e308 1 1"])
def test_colours_beyond_float_are_errors(run, tmp_path, value):
    # These came out as inf in the EXR.
    header = GOOD_NFF_HEADER.replace("b 0.1 0.1 0.1\n", "").replace("l 2 -4 3\n", "").replace(
        "f 1 0.5 0.2 0.8 0.2 20 0 1\n", "")
    r, scene = render_file(run, tmp_path, "colour.nff", header + value + "\ns 0 0 0 1\n")
    assert_clean_failure(r, tmp_path, f"{scene}:8:", "1e+308 is out of range", "float")


def test_define_out_of_range_names_the_define(run, tmp_path):
    text = ('{"conetrace_scene": 1, "params": {"r": 1},\n"camera": {"from": [0, -5, 0], "at": [0, 0, 0]},\n'
            '"shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": "$r"}]}\n')
    for value, why in [("1e39", "out of range"), ("-2", "must be > 0")]:
        r, scene = render_file(run, tmp_path, "d.json", text, "-D", f"r={value}")
        assert_clean_failure(r, tmp_path, f"{scene}:3:", f"-D r={value}: the sphere radius", why)


def inside_scene(radius):
    return GOOD_NFF_HEADER + TWENTY + f"s 0 -5 0 -{radius}\n"  # the eye at the centre


def alpha_rmse(run, tmp_path, a, b):
    j = tmp_path / "cmp.json"
    r = run("compare", a, b, "--channels", "AZ", "--json", j)
    assert r.code == 0, r
    return json.loads(j.read_text())


@pytest.mark.parametrize("accel", ACCELS)
def test_camera_inside_the_largest_sphere_renders_and_cone_agrees_with_ray(run, tmp_path, accel):
    # At the edge of the accepted range every pixel sees the sphere (or a small one): alpha
    # 1 in both modes (beyond it, Z is inf, pixels are black with alpha 1 and ray mode sees
    # only background).
    scene = tmp_path / "inside.nff"
    scene.write_text(inside_scene("1e15"))
    images = {}
    for mode in ["cone", "ray"]:
        images[mode] = tmp_path / f"{mode}.exr"
        # Scalar compositing: masks leave up to 1/64 of a cone open at the small spheres'
        # edges, as in front of any surface; summed exactly, alpha is 1 in both modes.
        extra = ["--spp", "4"] if mode == "ray" else ["--composite", "scalar"]
        r = run("render", scene, "-o", images[mode], "--accel", accel, "--mode", mode, "-q", *extra)
        assert r.code == 0, r
    ref = tmp_path / "ref.exr"
    r = run("render", scene, "-o", ref, "--accel", "brute", "--mode", "cone", "--composite", "scalar", "-q")
    assert r.code == 0, r
    m = alpha_rmse(run, tmp_path, images["cone"], ref)
    assert m["A"]["rmse"] == 0 and m["Z"]["rmse"] == 0, m  # identical to brute force (NaN fails)
    m = alpha_rmse(run, tmp_path, images["cone"], images["ray"])
    assert m["A"]["rmse"] == 0, m  # alpha 1 everywhere in both modes
    assert math.isfinite(m["Z"]["rmse"]), m  # inf - inf would be NaN
