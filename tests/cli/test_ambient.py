"""--ambient end to end: off by default (nothing traced), the settings and counters in the
stats JSON, ambient cones under by_kind.ambient and ambient rays under counters.rays."""
import json

from conftest import ROOT

FIGURE2 = ROOT / "scenes" / "figure2.json"


def stats_of(run, tmp_path, *args):
    stats = tmp_path / "s.json"
    r = run("render", FIGURE2, "--res", "16x16", "-o", tmp_path / "a.exr", "--stats", stats, "-q", *args)
    assert r.code == 0, r
    return json.loads(stats.read_text())


def test_ambient_is_off_by_default(run, tmp_path):
    j = stats_of(run, tmp_path)
    assert j["settings"]["ambient"] == "off"
    assert j["settings"]["ambient_traced"] is False
    assert "ambient" not in j["counters"]["by_kind"]
    assert j["counters"]["rays"]["ambient"] == 0


def test_ambient_cones_are_counted(run, tmp_path):
    j = stats_of(run, tmp_path, "--ambient", "cones", "--ambient-cones", "4", "--ambient-distance", "3")
    s = j["settings"]
    assert (s["ambient"], s["ambient_cones"], s["ambient_distance"], s["ambient_traced"]) == ("cones", 4, 3, True)
    cones = j["counters"]["by_kind"]["ambient"]["cones"]
    assert cones > 0 and cones % 4 == 0
    assert 0 < j["counters"]["ambient"]["clear"] <= cones


def test_ray_mode_traces_ambient_rays(run, tmp_path):
    j = stats_of(run, tmp_path, "--mode", "ray", "--ambient", "cones", "--ambient-rays", "3")
    assert j["counters"]["rays"]["ambient"] == 3 * j["counters"]["rays"]["hits"]
    assert "ambient" not in j["counters"]["by_kind"]


def test_constant_traces_nothing(run, tmp_path):
    j = stats_of(run, tmp_path, "--ambient", "constant")
    assert "ambient" not in j["counters"]["by_kind"] and j["counters"]["rays"]["ambient"] == 0


def test_bad_ambient_options_exit_2(run, tmp_path):
    for args in (["--ambient", "sky"], ["--ambient-cones", "1"], ["--ambient-distance", "-1"]):
        r = run("render", FIGURE2, "--res", "8x8", "-o", tmp_path / "b.exr", *args)
        assert r.code == 2, (args, r)
    assert not list(tmp_path.iterdir())
