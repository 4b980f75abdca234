"""Hybrid mode from the CLI (shading/hybrid.h): its stats section and AOVs, and its options
refused where they do not apply, before anything is written."""
import json

from conftest import ROOT

FIGURE2 = ROOT / "scenes" / "figure2.json"


def test_hybrid_reports_what_it_marked_and_refined(run, tmp_path):
    stats = tmp_path / "s.json"
    r = run("render", FIGURE2, "--mode", "hybrid", "--res", "48x48", "--target-error", "0.02", "--warnock",
            "-o", tmp_path / "h.exr", "--stats", stats)
    assert r.code == 0, r
    assert "hybrid" in r.out and "pixels marked unsure" in r.out, r
    j = json.loads(stats.read_text())
    h = j["hybrid"]
    assert j["settings"]["mode"] == "hybrid" and j["settings"]["target_error"] == 0.02, j["settings"]
    assert j["settings"]["hybrid_max_spp"] == 256
    assert 0 < h["marked"] < 48 * 48, h
    assert h["cone_kept"] + h["refined"] == h["marked"], h
    assert h["rays"] == j["counters"]["rays"]["primary"] >= 16 * h["marked"], (h, j["counters"]["rays"])
    assert set(h["marked_by"]) == {"overflow", "edge", "penumbra", "texture", "secondary", "terminator",
                                   "highlight"}, h
    assert h["marked_by"]["texture"] > 0, h
    info = run("compare", tmp_path / "h.exr", tmp_path / "h.exr", "--channels", "hybrid.unsure,hybrid.rays")
    assert info.code == 0, info


def test_hybrid_options_apply_to_hybrid_mode_only(run, tmp_path):
    for args, words in [(["--target-error", "0.01"], "--target-error applies to --mode hybrid only"),
                        (["--hybrid-max-spp", "64"], "--hybrid-max-spp applies to --mode hybrid only"),
                        (["--mode", "hybrid", "--spp", "4"], "hybrid mode takes --target-error"),
                        (["--mode", "hybrid", "--target-error", "0"], "--target-error")]:
        r = run("render", FIGURE2, *args, "-o", tmp_path / "x.exr")
        assert r.code == 2, (args, r)
        assert words in r.err, (args, r)
    assert list(tmp_path.iterdir()) == []
