"""--driver from the CLI (shading/driver_choice.h): auto says in the stats JSON and the
summary which driver rendered and why, a named driver is kept, and the combinations that
cannot apply are refused before anything is written."""
import json

from conftest import ROOT, SHARED

SIX_SPHERES = ROOT / "scenes" / "six_spheres.json"
TEAPOT = SHARED / "spd" / "teapot.nff"


def stats_of(run, tmp_path, scene, *args):
    stats = tmp_path / "s.json"
    r = run("render", scene, "--res", "64x64", "-o", tmp_path / "x.exr", "--stats", stats, *args)
    assert r.code == 0, r
    return r, json.loads(stats.read_text())


def test_auto_says_what_it_chose_and_why(run, tmp_path):
    # Six spheres: Warnock's lists are a fraction of the six primitives brute force tests.
    r, j = stats_of(run, tmp_path, SIX_SPHERES)
    d = j["driver"]
    assert j["settings"]["driver_requested"] == "auto" and j["settings"]["driver"] == d["chosen"] == "warnock", j
    assert j["settings"]["warnock"] is True and "warnock" in j, j["settings"]
    assert d["warnock_candidates_per_pixel"] <= d["max_list_ratio"] * d["pixel_candidates_per_pixel"], d
    assert d["pixel_candidates_per_pixel"] == 6 and d["sampled_pixels"] > 0 and d["choice_s"] >= 0, d
    assert "driver   warnock (auto: Warnock's lists hand a pixel" in r.out, r
    # The teapot's 2,256 small facets under fat rays: a 4x4 block's list is long.
    r, j = stats_of(run, tmp_path, TEAPOT)
    assert j["driver"]["chosen"] == "pixel" and "warnock" not in j and j["settings"]["warnock"] is False, j["driver"]


def test_a_named_driver_is_kept(run, tmp_path):
    for args, chosen in [(["--driver", "pixel"], "pixel"), (["--warnock"], "warnock"),
                         (["--driver", "warnock"], "warnock")]:
        r, j = stats_of(run, tmp_path, SIX_SPHERES, *args)
        assert j["driver"] == {"chosen": chosen, "why": "asked for"}, (args, j["driver"])
        assert ("warnock" in j) == (chosen == "warnock"), args


def test_driver_options_that_cannot_apply_are_refused(run, tmp_path):
    for args, words in [(["--warnock", "--driver", "pixel"], "--warnock is --driver warnock, not --driver pixel"),
                        (["--warnock", "--driver", "auto"], "--warnock is --driver warnock, not --driver auto"),
                        (["--mode", "ray", "--warnock"], "--warnock applies to --mode cone and hybrid only"),
                        (["--mode", "ray", "--driver", "warnock"],
                         "--driver warnock applies to --mode cone and hybrid only"),
                        (["--driver", "tiles"], "--driver")]:
        r = run("render", SIX_SPHERES, "--res", "16x16", *args, "-o", tmp_path / "x.exr")
        assert r.code == 2, (args, r)
        assert words in r.err, (args, r)
    assert list(tmp_path.iterdir()) == []
