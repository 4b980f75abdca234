"""tools/bench/mitsuba_peer.py, the translation of our scenes for Mitsuba 3: its geometry and
BSDF arithmetic always (plain Python), its images against conetrace's only where mitsuba
is installed (the project does not install it: `.venv/bin/pip install mitsuba`)."""
import importlib.util
import math
import sys
from pathlib import Path

import numpy as np
import pytest

import conetrace

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tools" / "bench"))
import mitsuba_peer as peer  # noqa: E402

HAS_MITSUBA = importlib.util.find_spec("mitsuba") is not None


def test_the_field_of_view_spans_our_pixels():
    edges = {"fov_deg": 40}
    assert peer.fov_x_deg(edges, 64, 64) == pytest.approx(40)
    # The larger dimension carries the angle: a tall image's horizontal angle is smaller.
    assert peer.fov_x_deg(edges, 32, 64) == pytest.approx(math.degrees(2 * math.atan(math.tan(math.radians(20)) / 2)))
    # NFF's angle spans the outer pixel centres: the image edges lie half a pixel beyond.
    centres = {"fov_deg": 40, "fov_convention": "pixel_centers"}
    assert peer.fov_x_deg(centres, 9, 9) == pytest.approx(math.degrees(2 * math.atan(math.tan(math.radians(20)) * 9 / 8)))


@pytest.mark.parametrize("normal,u,v", [([0, 0, 1], [1, 0, 0], [0, 1, 0]), ([0, 0, -1], [1, 0, 0], [0, 1, 0]),
                                        ([1, 0, 0], [0, 1, 0], [0, 0, 1]), ([0, 1, 0], [1, 0, 0], [0, 0, 1])])
def test_the_board_axes_are_those_of_the_format(normal, u, v):
    got_u, got_v = peer.board_axes(np.array(normal, float))
    assert np.allclose(got_u, u) and np.allclose(got_v, v)


def test_a_tilted_board_keeps_its_axes_in_the_plane():
    n = np.array([0.2, -0.3, 1.0])
    n /= np.linalg.norm(n)
    u, v = peer.board_axes(n)
    assert abs(u @ n) < 1e-12 and abs(v @ n) < 1e-12 and abs(u @ v) < 1e-12
    assert u[0] > 0.9 and v[1] > 0.9  # x and y projected: the largest normal component is z


def effective(bsdf, scale=1.0):
    """{leaf name: its weight in the blend tree x its value}: what each part contributes."""
    if bsdf["type"] == "blendbsdf":
        out = effective(bsdf["a"], scale * (1 - bsdf["weight"]))
        for k, v in effective(bsdf["b"], scale * bsdf["weight"]).items():
            out[k] = out.get(k, 0) + v
        return out
    return {bsdf["type"]: scale * bsdf["value"]}


@pytest.mark.parametrize("magnitudes", [[0.5], [0.3, 0.2], [0.6, 0.1, 0.25], [0.2, 0.2, 0.2, 0.3]])
def test_nested_blends_add_their_parts(magnitudes):
    parts = [(m, lambda k, m=m, i=i: {"type": f"part{i}", "value": k * m}) for i, m in enumerate(magnitudes)]
    got = effective(peer.bsdf_sum(parts))
    assert got == pytest.approx({f"part{i}": m for i, m in enumerate(magnitudes)})


def test_cylinder_facets_are_ours():
    # tools/bench's facets of a cylinder: N quads at our facet radius around the axis.
    facets = peer.cone_facets({"type": "cylinder", "base": [1, 2, 0], "apex": [1, 2, 3], "radius": 0.5, "segments": 7})
    assert len(facets) == 7
    rho = 0.5 * math.pi / (7 * math.sin(math.pi / 7))
    for f in facets:
        assert f.shape == (4, 3)
        assert np.allclose(np.hypot(f[:, 0] - 1, f[:, 1] - 2), rho)
        # Counterclockwise seen from outside: the Newell normal points away from the axis.
        centre = f.mean(axis=0)
        assert peer.newell_normal(f) @ (centre - [1, 2, centre[2]]) > 0


def test_a_diffuse_scene_loses_its_highlights_mirrors_and_sky():
    d = peer.diffuse(conetrace.load(ROOT / "scenes" / "glass.json").to_dict())
    assert all(m["ks"] == 0 and m["reflect"] == 0 and m["transmittance"] == 0 for m in d["materials"].values())
    assert d["background"] == [0.0, 0.0, 0.0] and "ambient" not in d
    assert all(light["shadows"] for light in d["lights"])
    conetrace.load(d)  # still a scene


def test_mirrors_stay_where_asked():
    # figure3's balls (peer_equal_error.py): mirrors and their spreads kept, highlights gone.
    d = peer.diffuse(conetrace.load(ROOT / "scenes" / "figure3.json").to_dict(), keep_mirrors=True)
    balls = [d["materials"][k] for k in ("mirror_left", "mirror_middle", "mirror_right")]
    assert [m["reflect"] for m in balls] == [0.8] * 3
    assert [m["reflect_spread"] for m in balls] == pytest.approx([0.0, 0.2, 0.4])
    assert all(m["ks"] == 0 for m in d["materials"].values())
    assert d["background"] == [0.0, 0.0, 0.0] and "ambient" not in d
    conetrace.load(d)


needs_mitsuba = pytest.mark.skipif(not HAS_MITSUBA, reason="mitsuba is not installed (.venv/bin/pip install mitsuba)")


def both(name, res, mitsuba_spp, ray_spp):
    """The scene made diffuse with falling-off point lights, by conetrace's ray mode and by
    Mitsuba: (ours, theirs) as (res, res, 3) arrays."""
    peer.import_mitsuba(quiet=True)
    d = peer.diffuse(conetrace.load(ROOT / "scenes" / name).to_dict())
    d["camera"]["resolution"] = [res, res]
    d = peer.with_falloff(d, peer.scene_bounds(d)[0])
    ours = np.array(conetrace.load(d).render(mode="ray", spp=ray_spp, shadow_rays=4, footprint="equal-area").rgba)
    theirs, _ = peer.render_passes(peer.Translation(d).scenes(mitsuba_spp), mitsuba_spp)
    return ours[:, :, :3].astype(np.float64), theirs


@needs_mitsuba
def test_mitsuba_renders_six_spheres_as_we_do():
    ours, theirs = both("six_spheres.json", 48, 64, 16)
    # Same camera (a mirrored or shifted image would differ by about the mean), same light
    # units (pi and the falloff: the means agree), the same shadows.
    assert np.mean(theirs) == pytest.approx(np.mean(ours), rel=0.03)
    assert np.mean(np.abs(theirs - ours)) < 0.05 * np.mean(ours)


@needs_mitsuba
def test_mitsuba_lays_figure2s_checkerboard_as_we_do():
    ours, theirs = both("figure2.json", 64, 64, 16)
    assert np.mean(theirs) == pytest.approx(np.mean(ours), rel=0.03)
    # Swapped colours measured 0.79 of the mean; what is left is the filters' difference
    # at the squares' edges (a box against our disk) and the noise.
    assert np.mean(np.abs(theirs - ours)) < 0.15 * np.mean(ours)
