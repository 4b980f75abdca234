"""Mirror reflections end to end: off at --bounces 0 (nothing traced), reflected cones under
by_kind.reflection and bounce rays under counters.rays, the settings in the stats JSON,
bounce rays counted against --max-rays, and a material's reflect_spread checked where it
is written."""
import json

from conftest import ROOT
from test_bad_input import assert_clean_failure, render_file

FIGURE3 = ROOT / "scenes" / "figure3.json"


def stats_of(run, tmp_path, *args):
    stats = tmp_path / "s.json"
    r = run("render", FIGURE3, "--res", "24x24", "-o", tmp_path / "a.exr", "--stats", stats, "-q", *args)
    assert r.code == 0, r
    return json.loads(stats.read_text())


def test_no_reflection_is_traced_at_no_bounces(run, tmp_path):
    # figure3.json asks for --bounces 4 ("render"); without a scene's word the default is 0
    # (test_scene_render_defaults.py).
    j = stats_of(run, tmp_path, "--bounces", "0")
    assert j["settings"]["bounces"] == 0
    assert "reflection" not in j["counters"]["by_kind"]
    assert j["counters"]["rays"]["bounce"] == 0


def test_reflected_cones_are_counted(run, tmp_path):
    j = stats_of(run, tmp_path, "--bounces", "2", "--min-contribution", "0.001")
    s = j["settings"]
    assert (s["bounces"], s["min_contribution"]) == (2, 0.001)
    reflected = j["counters"]["by_kind"]["reflection"]
    assert reflected["cones"] > 0 and reflected["hits"] > 0
    assert set(j["counters"]["reflections"]) == {"below_contribution", "at_depth_limit", "converging"}


def test_ray_mode_traces_bounce_rays(run, tmp_path):
    j = stats_of(run, tmp_path, "--mode", "ray", "--bounces", "1", "--bounce-rays", "4")
    assert j["counters"]["rays"]["bounce"] > 0
    assert "reflection" not in j["counters"]["by_kind"]


def test_bounce_rays_count_against_the_limit(run, tmp_path):
    # 16 x 16 pixels x 4 rays; a dull mirror, 2 bounces, 3 rays at the first, each going on
    # as one: 1 + 3 + 3 rays a path.
    scene = json.dumps({"conetrace_scene": 1, "camera": {"from": [0, -5, 1], "at": [0, 0, 0], "resolution": [16, 16]},
                        "materials": {"m": {"kd": 0, "reflect": 0.9, "reflect_spread": 0.1}},
                        "lights": [{"type": "point", "position": [0, -5, 5]}],
                        "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m"}]})
    args = ["--mode", "ray", "--spp", "4", "--bounces", "2", "--bounce-rays", "3"]
    r, _ = render_file(run, tmp_path, "ok.json", scene, *args, "--max-rays", "7167")
    assert_clean_failure(r, tmp_path, "7168 rays (1024 primary rays, each with up to 6 reflected and refracted rays)", "--max-rays")
    r, _ = render_file(run, tmp_path, "ok.json", scene, *args, "--max-rays", "7168")
    assert r.code == 0, r


def test_a_spread_past_its_range_names_its_place(run, tmp_path):
    scene = ('{"conetrace_scene": 1,\n'
             ' "materials": {"m": {"reflect": 0.5,\n'
             '                     "reflect_spread": 15}},\n'
             ' "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m"}]}\n')
    r, path = render_file(run, tmp_path, "bad.json", scene)
    assert_clean_failure(r, tmp_path, f"{path}:3:", "reflect_spread must be in [0, 1.5]")
