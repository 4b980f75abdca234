"""Refraction end to end: the glass scene's refracted cones under by_kind.refraction and
counters.refractions, ray mode's refracted rays under counters.rays.bounce, the SPD mount
scene's glass (NFF's T and index) refracting, and a material's transmittance, index and
transmit_spread checked where they are written."""
import json

from conftest import ROOT, SHARED
from test_bad_input import assert_clean_failure, render_file

GLASS = ROOT / "scenes" / "glass.json"


def stats_of(run, tmp_path, scene, *args):
    stats = tmp_path / "s.json"
    r = run("render", scene, "--res", "24x24", "-o", tmp_path / "a.exr", "--stats", stats, "-q", *args)
    assert r.code == 0, r
    return json.loads(stats.read_text())


def test_refracted_cones_are_counted(run, tmp_path):
    j = stats_of(run, tmp_path, GLASS, "--bounces", "4")
    c = j["counters"]
    assert c["by_kind"]["refraction"]["cones"] > 0 and c["by_kind"]["refraction"]["hits"] > 0
    assert c["by_kind"]["reflection"]["cones"] > 0  # Fresnel's share
    assert set(c["refractions"]) == {"below_contribution", "at_depth_limit", "converging", "total_internal"}
    assert c["refractions"]["converging"] > 0  # into and out of the ball
    assert c["secondary_over_budget"] == 0


def test_nothing_refracts_at_no_bounces(run, tmp_path):
    # glass.json asks for 4 ("render"); --bounces 0 given wins.
    c = stats_of(run, tmp_path, GLASS, "--bounces", "0")["counters"]
    assert "refraction" not in c["by_kind"] and "reflection" not in c["by_kind"]


def test_ray_mode_traces_refracted_rays(run, tmp_path):
    j = stats_of(run, tmp_path, GLASS, "--mode", "ray", "--bounces", "2")
    assert j["counters"]["rays"]["bounce"] > 0
    assert "refraction" not in j["counters"]["by_kind"]


def test_the_mount_scenes_glass_refracts(run, tmp_path):
    # mount.nff: four spheres of T 0.9, index 1.5 on a fractal mountain.
    c = stats_of(run, tmp_path, SHARED / "spd" / "mount.nff", "--bounces", "2")["counters"]
    assert c["by_kind"]["refraction"]["cones"] > 0


def bad_material(key, value):
    return ('{"conetrace_scene": 1, "camera": {"from": [0, -5, 0], "at": [0, 0, 0]},\n'
            ' "materials": {"m": {"transmittance": 0.5,\n'
            f'                     "{key}": {value}}}}},\n'
            ' "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m"}]}\n')


def test_a_transmit_spread_past_its_range_names_its_place(run, tmp_path):
    r, path = render_file(run, tmp_path, "bad.json", bad_material("transmit_spread", 2))
    assert_clean_failure(r, tmp_path, f"{path}:3:", "transmit_spread must be in [0, 1.5]")


def test_an_index_past_its_range_names_its_place(run, tmp_path):
    r, path = render_file(run, tmp_path, "bad.json", bad_material("ior", 1000))
    assert_clean_failure(r, tmp_path, f"{path}:2:", "index of refraction 1000 is out of range")


def test_an_nff_transmittance_past_one_names_its_line(run, tmp_path):
    scene = "v\nfrom 0 -5 0\nat 0 0 0\nup 0 0 1\nangle 40\nhither 1\nresolution 8 8\nf 1 1 1 0.5 0 1 1.5 1.5\ns 0 0 0 1\n"
    r, path = render_file(run, tmp_path, "bad.nff", scene)
    assert_clean_failure(r, tmp_path, f"{path}:8:", "transmittance 1.5 is out of range")


def test_the_pixel_trace_counts_secondary_cones_by_kind(run):
    # 24x24: pixel (6, 12) looks through the glass ball.
    r = run("render", GLASS, "--res", "24x24", "--bounces", "4", "--pixel", "6,12")
    assert r.code == 0, r
    lines = r.out.splitlines()
    assert any(line.startswith("  refraction cones ") and "candidates" in line for line in lines), r.out
    assert any(line.startswith("  reflection cones ") for line in lines), r.out


def test_a_reflect_above_one_names_its_place(run, tmp_path):
    # Above 1, two facing mirrors would make the light grow at every bounce.
    r, path = render_file(run, tmp_path, "bad.json", bad_material("reflect", 1.5))
    assert_clean_failure(r, tmp_path, f"{path}:3:", "reflect must be in [0, 1]")


def test_facing_mirrors_that_reflect_everything_stay_finite(run, tmp_path):
    scene = json.dumps({"conetrace_scene": 1,
                        "camera": {"from": [0, 0, 0], "at": [1, 0.2, 0.1], "up": [0, 0, 1], "resolution": [8, 8]},
                        "background": [1e9, 1e9, 1e9], "materials": {"m": {"kd": 0, "reflect": 1, "transmittance": 1,
                                                                           "ior": 1.5}},
                        "shapes": [{"type": "plane", "point": [0, -1, 0], "normal": [0, 1, 0], "material": "m"},
                                   {"type": "plane", "point": [0, 1, 0], "normal": [0, -1, 0], "material": "m"}]})
    for mode in ("cone", "ray"):
        r, _ = render_file(run, tmp_path, "hot.json", scene, "--bounces", "16", "--min-contribution", "0",
                           "--mode", mode)
        assert r.code == 0, r
        c = run("compare", tmp_path / "out.exr", tmp_path / "out.exr", "--json", tmp_path / "c.json")
        assert c.code == 0, c  # 3 would mean NaN or inf
