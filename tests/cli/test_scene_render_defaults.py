"""A scene's own render defaults (JSON "render": {"bounces": 4}): applied under the flags
given, named file:line:col where a name or a value is wrong, and never a reason to write a
file."""
import json

from conftest import ROOT
from test_bad_input import assert_clean_failure, render_file


def mirror_scene(render=None):
    doc = {"conetrace_scene": 1, "camera": {"from": [0, -5, 1], "at": [0, 0, 0], "resolution": [16, 16]},
           "materials": {"m": {"kd": 0.1, "reflect": 0.9}},
           "lights": [{"type": "point", "position": [0, -5, 5]}],
           "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m"}]}
    if render is not None:
        doc["render"] = render
    return json.dumps(doc, indent=1)


def settings(tmp_path):
    return json.loads((tmp_path / "stats.json").read_text())["settings"]


def test_a_scene_without_a_render_block_keeps_every_default(run, tmp_path):
    r, _ = render_file(run, tmp_path, "s.json", mirror_scene())
    assert r.code == 0, r
    assert settings(tmp_path)["bounces"] == 0


def test_the_scene_sets_what_no_flag_gives(run, tmp_path):
    r, _ = render_file(run, tmp_path, "s.json", mirror_scene({"bounces": 3, "min-contribution": 0.002}))
    assert r.code == 0, r
    s = settings(tmp_path)
    assert (s["bounces"], s["min_contribution"]) == (3, 0.002)
    assert json.loads((tmp_path / "stats.json").read_text())["counters"]["by_kind"]["reflection"]["cones"] > 0


def test_a_flag_given_wins_over_the_scene(run, tmp_path):
    r, _ = render_file(run, tmp_path, "s.json", mirror_scene({"bounces": 3, "min_contribution": 0.002}),
                       "--bounces", "1")
    assert r.code == 0, r
    s = settings(tmp_path)
    assert (s["bounces"], s["min_contribution"]) == (1, 0.002)


def test_a_ray_mode_setting_does_not_stop_a_cone_render(run, tmp_path):
    # --spp given in cone mode is refused; a scene's spp is its default for ray mode.
    r, _ = render_file(run, tmp_path, "s.json", mirror_scene({"spp": 16}))
    assert r.code == 0, r
    r, _ = render_file(run, tmp_path, "s.json", mirror_scene({"spp": 16}), "--mode", "ray")
    assert r.code == 0, r
    assert settings(tmp_path)["spp"] == 16


def test_the_shipped_mirror_and_glass_scenes_follow_their_reflections(run, tmp_path):
    for name in ("figure3.json", "glass.json"):
        stats = tmp_path / f"{name}.stats.json"
        r = run("render", ROOT / "scenes" / name, "--res", "16x16", "-o", tmp_path / "a.exr", "--stats", stats, "-q")
        assert r.code == 0, r
        assert json.loads(stats.read_text())["settings"]["bounces"] == 4, name


def test_wrong_names_and_values_name_their_place(run, tmp_path):
    cases = [({"bounce": 2}, "did you mean 'bounces'?"),
             ({"bounces": 2.5}, "expected an integer, got 2.5"),
             ({"bounces": 99}, "--bounces: 99 is not in [0, 16]"),
             ({"shadow": "fuzzy"}, "'fuzzy' is not one of"),
             ({"res": "8x8"}, "the resolution is the camera's"),
             ({"colour": 1}, "no such option"),
             ({"stats": "x.json"}, "not an option a scene sets"),
             ({"max_memory": "1G"}, "not an option a scene sets"),
             ({"bounces": [2]}, "expected a number, true/false or a name")]
    for render, needle in cases:
        r, scene = render_file(run, tmp_path, "s.json", mirror_scene(render))
        line = next(i for i, text in enumerate(scene.read_text().splitlines(), 1) if '"render"' in text) + 1
        assert_clean_failure(r, tmp_path, f"s.json:{line}:", needle)
