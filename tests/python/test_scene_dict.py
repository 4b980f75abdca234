"""Scene.to_dict: the loaded scene written back in the .json format. Loading that dict must
render the same pixels, bit for bit, whatever the scene was made of (NFF, meshes,
cylinders, patches with vertex normals, params and -D, lights of every kind), and an
edited dict loads as the changed scene."""
import copy
import json
import math
import re
from pathlib import Path

import numpy as np
import pytest

import conetrace

ROOT = Path(__file__).resolve().parents[2]
SCENES = ROOT / "scenes"
SPD = ROOT.parent / "shared" / "spd"


def assert_same_pixels(a, b):
    assert a.channels == b.channels
    assert np.array_equal(a.pixels.view(np.uint32), b.pixels.view(np.uint32))


def round_trip(scene, **render):
    """Renders `scene` and the scene loaded from its dict; returns both images and the dict."""
    d = scene.to_dict()
    json.dumps(d)  # JSON-shaped: nothing but dicts, lists, str, numbers and bools
    again = conetrace.load(d)
    assert again.counts == scene.counts
    return scene.render(**render), again.render(**render), d


@pytest.mark.parametrize("name,render", [
    ("six_spheres.json", {}),
    ("figure2.json", {}),
    ("figure2.json", {"mode": "ray", "spp": 2}),
    ("glass.json", {"bounces": 3}),
    ("examples/all_shapes.json", {}),
    ("examples/checker.json", {}),
])
def test_a_json_scene_renders_the_same_pixels_from_its_dict(name, render):
    a, b, _ = round_trip(conetrace.load(SCENES / name), res="40x32", **render)
    assert_same_pixels(a, b)


@pytest.mark.parametrize("name", ["tetra.nff", "teapot.nff", "rings.nff", "balls.nff"])
def test_an_spd_scene_renders_the_same_pixels_from_its_dict(name):
    if not (SPD / name).is_file():
        pytest.skip(f"{SPD / name} is not here")
    # rings has cylinders (with 7 facets each: the count travels with each shape), the
    # teapot patches with vertex normals, tetra and balls plain polygons and spheres.
    scene = conetrace.load(SPD / name, cylinder_segments=7)
    a, b, d = round_trip(scene, res="32x32")
    assert_same_pixels(a, b)
    assert d["camera"]["fov_convention"] == "pixel_centers"
    if name == "rings.nff":
        assert {s["segments"] for s in d["shapes"] if s["type"] in ("cylinder", "cone")} == {7}
    if name == "teapot.nff":
        assert any("normals" in s for s in d["shapes"])


def test_params_and_defines_are_resolved():
    with pytest.warns(UserWarning, match="overrides"):
        scene = conetrace.load(SCENES / "figure2.json", {"radiance": 35, "dark_squares": [0, 0, 1]})
    d = scene.to_dict()
    assert "params" not in d
    assert d["lights"][0]["color"] == [35.0, 35.0, 35.0]
    assert d["materials"]["board"]["texture"]["colors"][1] == [0.0, 0.0, 1.0]
    a, b, _ = round_trip(scene, res="32x32")
    assert_same_pixels(a, b)


def test_every_light_kind_and_the_sky_come_back():
    scene = conetrace.load({
        "conetrace_scene": 1,
        "camera": {"from": [0, -6, 2], "at": [0, 0, 0.5], "resolution": [32, 32]},
        "background": [0.1, 0.2, 0.3], "ambient": {"color": [0.2, 0.2, 0.25]},
        "materials": {"m": {"color": [0.7, 0.6, 0.5], "ks": 0.2, "shine": 20, "reflect": 0.3, "reflect_spread": 0.1}},
        "lights": [{"type": "point", "position": [2, -3, 4], "power": 300, "color": [1, 0.9, 0.8]},
                   {"type": "point", "position": [-2, -3, 4], "intensity": 0.3, "shadows": False},
                   {"type": "directional", "direction": [0.3, 0.4, -1], "intensity": 0.4},
                   {"type": "sphere", "position": [0, -2, 3], "radius": 0.3, "power": 50, "visible": False},
                   {"type": "sphere", "position": [1, 2, 3], "radius": 0.4, "radiance": 3}],
        "shapes": [{"type": "plane", "point": [0, 0, 0], "normal": [0.1, 0, 1], "material": "m"},
                   {"type": "sphere", "center": [0, 0, 1], "radius": 0.8, "material": "m"},
                   {"type": "sphere", "center": [0, 0, 1], "radius": 3, "inside_visible": True}]})
    d = scene.to_dict()
    point, plain, directional, hidden, shown = d["lights"]
    assert point["power"] == 4 * math.pi and point["color"] == pytest.approx([300 / (4 * math.pi) * c for c in (1, 0.9, 0.8)])
    assert "power" not in plain and plain["shadows"] is False
    assert hidden["visible"] is False and shown["visible"] is True
    # The visible light's emitter sphere comes back from its light, not as a shape.
    assert sum(s["type"] == "sphere" for s in d["shapes"]) == 2
    assert d["ambient"] == {"color": [0.2, 0.2, 0.25]}
    for render in ({}, {"mode": "ray", "spp": 2}, {"ambient": "cones", "bounces": 2}):
        a, b, _ = round_trip(scene, res="32x32", **render)
        assert_same_pixels(a, b)


def test_an_edited_dict_loads_as_the_changed_scene():
    scene = conetrace.load(SCENES / "six_spheres.json")
    d = scene.to_dict()
    edited = copy.deepcopy(d)
    edited["shapes"][0]["radius"] *= 1.5
    edited["materials"]["red"]["color"] = [0.1, 0.9, 0.1]
    before, after = scene.render(res="32x32"), conetrace.load(edited).render(res="32x32")
    assert not np.array_equal(before.rgba, after.rgba)
    assert scene.to_dict() == d  # the scene itself is unchanged, and each call makes a new dict


@pytest.mark.parametrize("shape,message", [
    ({"type": "polygon", "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "normals": [[0, 0, 1]]},
     "expected an array of 3 [x, y, z] normals"),
    ({"type": "polygon", "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "normals": [[0, 0, 1], [0, 0, 0], [0, 0, 1]]},
     "normal 1 is zero"),
    ({"type": "cylinder", "base": [0, 0, 0], "apex": [0, 0, 1], "radius": 1, "segments": 2},
     "segments must be an integer 3..4096"),
    ({"type": "cone", "base": [0, 0, 0], "base_radius": 1, "apex": [0, 0, 1], "apex_radius": 0, "segments": 7.5},
     "segments must be an integer 3..4096"),
])
def test_the_keys_that_carry_a_loaded_scene_back_are_checked(shape, message):
    scene = {"conetrace_scene": 1, "camera": {"from": [0, -5, 1], "at": [0, 0, 0]},
             "lights": [{"type": "point", "position": [0, -5, 5]}], "shapes": [shape]}
    with pytest.raises(conetrace.SceneError, match=r"scene\.json:\d+:\d+: .*" + re.escape(message)):
        conetrace.load(scene)
