"""The package against the CLI: the same pixels, counters and settings, every option a
keyword with the CLI's default (under a scene's own "render" defaults), scene errors at
file:line:col, dict scenes, the GIL
released while rendering, Ctrl-C stopping a render, the stubs up to date."""
import json
import os
import re
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import conetrace

ROOT = Path(__file__).resolve().parents[2]
SCENES = ROOT / "scenes"


def assert_same_channels(read, image):
    """An image file read back (names, pixels) holds the image's channels bit for bit (the
    EXR reader may order them otherwise)."""
    names, pixels = read
    assert sorted(names) == sorted(image.channels)
    for i, name in enumerate(names):
        assert np.array_equal(pixels[:, :, i].view(np.uint32), image[name].view(np.uint32)), name


@pytest.mark.parametrize("scene,extra", [
    ("six_spheres.json", {}),
    ("six_spheres.json", {"warnock": True}),
    ("six_spheres.json", {"driver": "pixel"}),
    ("figure2.json", {}),
    ("figure2.json", {"mode": "ray", "spp": 4}),
])
def test_same_pixels_and_counters_as_the_cli(cli, tmp_path, scene, extra):
    flags = []
    for name, value in extra.items():
        flags += ["--" + name.replace("_", "-")] + ([] if value is True else [str(value)])
    exr, stats = tmp_path / "cli.exr", tmp_path / "cli.json"
    r = cli("render", SCENES / scene, "--res", "48x40", "-o", exr, "--stats", stats, "-q", *flags)
    assert r.returncode == 0, r.stderr
    image = conetrace.load(SCENES / scene).render(res="48x40", **extra)

    # Bit for bit: the same code renders both, and every pixel depends on its coordinates only.
    assert_same_channels(conetrace.read_image(exr), image)
    assert image.pixels.shape == (40, 48, len(image.channels))

    want = json.loads(stats.read_text())
    got = image.stats
    assert got["counters"] == want["counters"]
    assert got["settings"] == want["settings"]
    assert got["scene"] == want["scene"]
    assert got["image"]["width"] == 48 and got["image"]["height"] == 40
    assert set(got) == set(want)


def test_the_image_writers_write_what_the_cli_reads(cli, tmp_path):
    image = conetrace.load(SCENES / "six_spheres.json").render(res="32x32")
    image.write(tmp_path / "py.exr")
    image.write(tmp_path / "py.png")
    assert_same_channels(conetrace.read_image(tmp_path / "py.exr"), image)
    r = cli("render", SCENES / "six_spheres.json", "--res", "32x32", "-o", tmp_path / "cli.png", "-q")
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "py.png").read_bytes() == (tmp_path / "cli.png").read_bytes()
    with pytest.raises(conetrace.UsageError, match="must end in .exr or .png"):
        image.write(tmp_path / "py.tif")


def cli_help_options(cli):
    """--help's long flags: {flag: (type text, default or None)}."""
    r = cli("render", "--help")
    assert r.returncode == 0
    options = {}
    for line in r.stdout.splitlines():
        m = re.match(r"\s+(?:-\w,)?(--[\w-]+)(?: (\S.*?))?(?:\s{2,}|$)", line)
        if not m or m.group(1) == "--help":
            continue
        kind, default = m.group(2), None
        if kind and "=" in kind:
            kind, default = kind.rsplit("=", 1)
        options[m.group(1)] = (kind, default)
    return options


def test_every_cli_option_is_in_the_table_with_its_defaults(cli):
    helped = cli_help_options(cli)
    table = {o["flag"]: o for o in conetrace.OPTIONS}
    assert set(helped) == set(table)
    for flag, (kind, default) in helped.items():
        o = table[flag]
        if o["type"] == "flag":
            assert kind is None and isinstance(o["default"], bool), flag
        elif o["type"] == "int":
            assert kind.startswith("INT"), flag
            assert f"[{o['min']} - {o['max']}]" in kind, flag
        elif o["type"] == "float":
            assert kind.startswith("FLOAT"), flag
        elif o["type"] == "choice":
            assert kind == "TEXT:{" + ",".join(o["choices"]) + "}", flag
            assert o["default"] in o["choices"], flag
        if default is not None:
            assert default == str(o["default"]), flag


def test_every_render_and_load_option_is_a_keyword_with_the_cli_default():
    import inspect
    render = inspect.signature(conetrace.render).parameters
    method = inspect.signature(conetrace.Scene.render).parameters
    load = inspect.signature(conetrace.load).parameters
    for o in conetrace.OPTIONS:
        if o["scope"] == "cli":
            assert o["name"] not in render and o["name"] not in load
            continue
        params = render if o["scope"] == "render" else load
        assert params[o["name"]].kind == inspect.Parameter.KEYWORD_ONLY
        assert params[o["name"]].default == o["default"], o["name"]
        if o["scope"] == "render":
            assert method[o["name"]].default == o["default"]
    # What the CLI keeps to itself: its outputs, its printing, one pixel's trace, -D (load's
    # `defines`).
    cli_only = {o["name"] for o in conetrace.OPTIONS if o["scope"] == "cli"}
    assert cli_only == {"output", "deep", "stats", "define", "quiet", "no_partial", "pixel"}


def test_defaults_render_as_the_cli_does_without_options(cli, tmp_path):
    scene = conetrace.load(SCENES / "six_spheres.json")
    everything = {o["name"]: o["default"] for o in conetrace.OPTIONS if o["scope"] == "render"}
    # Cone mode refuses these when given, as the CLI does.
    for name in ("spp", "shadow", "target_error", "hybrid_max_spp"):
        del everything[name]
    everything["res"] = "24x24"
    assert np.array_equal(scene.render(**everything).pixels, scene.render(res="24x24").pixels)


def test_bad_options_raise():
    scene = conetrace.load(SCENES / "six_spheres.json")
    with pytest.raises(TypeError, match="did you mean 'hitlist'"):
        scene.render(hitlis=3)
    with pytest.raises(TypeError, match="unexpected keyword argument 'stats'"):
        scene.render(stats="x.json")
    with pytest.raises(conetrace.UsageError, match=r"hitlist: 0 is not in \[1, 64\]"):
        scene.render(hitlist=0)
    with pytest.raises(conetrace.UsageError, match="not one of exact, approx"):
        scene.render(coverage="fast")
    with pytest.raises(TypeError, match="expected an int"):
        scene.render(hitlist="8")
    with pytest.raises(conetrace.UsageError, match="--spp applies to --mode ray only"):
        scene.render(spp=4)
    with pytest.raises(conetrace.UsageError, match="expected WIDTHxHEIGHT"):
        scene.render(res="64")


def test_scene_errors_name_file_line_col(tmp_path):
    bad = tmp_path / "bad.json"
    text = (SCENES / "six_spheres.json").read_text().replace('"radius": 1.1', '"radius": -1.1')
    bad.write_text(text)
    line = next(i for i, l in enumerate(text.splitlines(), 1) if '"radius": -1.1' in l)
    with pytest.raises(conetrace.SceneError) as e:
        conetrace.load(bad)
    assert re.search(re.escape(str(bad)) + rf":{line}:\d+: error: the sphere radius must be > 0", str(e.value))
    assert isinstance(e.value, ValueError)
    with pytest.raises(conetrace.SceneError, match=r"nowhere\.json"):
        conetrace.load(tmp_path / "nowhere.json")


def test_dict_scenes_render_as_their_file_and_name_their_errors():
    data = json.loads((SCENES / "six_spheres.json").read_text())
    from_file = conetrace.load(SCENES / "six_spheres.json").render(res="32x24")
    from_dict = conetrace.load(data).render(res="32x24")
    assert np.array_equal(from_file.pixels, from_dict.pixels)
    assert from_dict.stats["counters"] == from_file.stats["counters"]

    data["shapes"][0]["radius"] = -1
    with pytest.raises(conetrace.SceneError, match=r"my_scene\.json:\d+:\d+: error: the sphere radius"):
        conetrace.load(data, name="my_scene.json")


def test_a_scene_s_render_block_sets_the_defaults_under_the_keywords_given(cli, tmp_path):
    # figure3.json asks for --bounces 4; a keyword wins, as a flag does; a bad value raises
    # SceneError at its place when the scene renders.
    scene = conetrace.load(SCENES / "figure3.json")
    assert scene.render(res="16x16").stats["settings"]["bounces"] == 4
    assert scene.render(res="16x16", bounces=1).stats["settings"]["bounces"] == 1
    exr, stats = tmp_path / "f3.exr", tmp_path / "f3.json"
    assert cli("render", SCENES / "figure3.json", "--res", "16x16", "-o", exr, "--stats", stats, "-q").returncode == 0
    assert_same_channels(conetrace.read_image(exr), scene.render(res="16x16"))
    data = scene.to_dict()
    assert data["render"] == {"bounces": 4}
    data["render"] = {"bounces": 99}
    with pytest.raises(conetrace.SceneError, match=r"f3\.json:\d+:\d+: error: render option 'bounces': --bounces"):
        conetrace.load(data, name="f3.json").render(res="16x16")


def test_defines_are_the_cli_s_d(cli, tmp_path):
    with pytest.warns(UserWarning, match="overrides resolution"):
        scene = conetrace.load(SCENES / "six_spheres.json", defines={"resolution": [20, 10]})
    assert scene.camera["resolution"] == [20, 10]
    image = scene.render()
    assert (image.width, image.height) == (20, 10)
    exr = tmp_path / "d.exr"
    assert cli("render", SCENES / "six_spheres.json", "-D", "resolution=[20,10]", "-o", exr, "-q").returncode == 0
    assert_same_channels(conetrace.read_image(exr), image)
    with pytest.raises(conetrace.SceneError, match="names no declared param"):
        conetrace.load(SCENES / "six_spheres.json", defines={"nothing": 1})


def test_the_camera_changes_between_renders():
    scene = conetrace.load(SCENES / "six_spheres.json")
    before = scene.render(res="16x16")
    camera = scene.camera
    scene.set_camera(from_=[0.0, -14.0, 3.0], resolution=[24, 12])
    assert scene.camera["from"] == [0.0, -14.0, 3.0]
    after = scene.render()
    assert (after.width, after.height) == (24, 12)
    scene.set_camera(**{"from": camera["from"]})
    assert np.array_equal(scene.render(res="16x16").pixels, before.pixels)
    with pytest.raises(KeyError):
        scene.set_camera(zoom=2)


def test_arrays_outlive_their_image_and_name_every_aov():
    pixels = conetrace.load(SCENES / "six_spheres.json").render(res="16x16", warnock=True)
    image = pixels
    rgba, aovs, z = image.rgba, image.aovs, image["Z"]
    assert rgba.shape == (16, 16, 4) and rgba.dtype == np.float32
    assert list(aovs) == image.channels[4:] and "warnock.depth" in aovs
    del image, pixels
    assert np.isfinite(rgba).all() and (z >= 0).all()


def test_rendering_releases_the_gil():
    # With a switch interval far longer than the render, another thread runs during it only
    # if the render lets go of the GIL; that thread counts what it sees while it runs.
    scene = conetrace.load(SCENES / "six_spheres.json")
    state = {"rendering": False, "stop": False, "seen": 0, "loops": 0}
    started = threading.Event()

    def count():
        started.set()
        while not state["stop"]:
            state["loops"] += 1
            if state["rendering"]:
                state["seen"] += 1
            time.sleep(0.0001)  # lets go of the GIL: the main thread takes it back

    old = sys.getswitchinterval()
    sys.setswitchinterval(30)
    try:
        t = threading.Thread(target=count)
        t.start()
        started.wait()
        state["rendering"] = True
        scene.render(res="256x256", threads=1)
        state["rendering"] = False
        state["stop"] = True
        t.join()
    finally:
        sys.setswitchinterval(old)
    assert state["seen"] > 0, state


def test_ctrl_c_stops_a_render_with_keyboard_interrupt():
    # Ray mode at 65,536 spp at 512x512 would take about twenty minutes here; SIGINT (what
    # Ctrl-C sends) a quarter second in must stop it between tiles and raise. A render that
    # did not see it would run to its end and only then raise: the bound tells them apart.
    scene = conetrace.load(SCENES / "six_spheres.json")
    timer = threading.Timer(0.25, lambda: os.kill(os.getpid(), signal.SIGINT))
    started = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        scene.render(res="512x512", mode="ray", spp=65536, max_rays=2**62)
    timer.join()
    assert time.monotonic() - started < 120, "the render ran on after SIGINT"
    assert scene.render(res="8x8").rgba.shape == (8, 8, 4)  # and the package renders again


def test_stubs_are_up_to_date_and_name_the_module():
    stubs = ROOT / "tools/python/conetrace/__init__.pyi"
    r = subprocess.run([sys.executable, ROOT / "tools/python/gen_stubs.py", "--check"], capture_output=True,
                       text=True)
    assert r.returncode == 0, r.stderr
    text = stubs.read_text()
    for name in conetrace.__all__:
        assert re.search(rf"^(class|def) {name}\b|^{name}:", text, re.M), name
    for o in conetrace.OPTIONS:
        if o["scope"] != "cli":
            assert re.search(rf"^\s+{o['name']}: ", text, re.M), o["name"]
