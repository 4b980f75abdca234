#!/usr/bin/env python3
"""Shadow cones (issue 15): time and error of cone mode's shadow cones beside shadow rays.

- figure2 (scenes/figure2.json, both board colours one plain grey unless --checker: cone
  mode point-samples textures, which would swamp the shadows' error): cone mode (shadow
  cones), cone mode with --shadow ray, and ray mode at 4 to 1,024 spp, against ray mode
  with many rays over the pixel and many shadow rays per hit (--ref-spp x --ref-shadow-rays);
- the SPD teapot made diffuse (every `f` line's Ks 0, background black, written into a
  temporary directory) against ray mode at --teapot-ref-spp: --shadow ray and --shadow cone,
  each at --hitlist 8 (the default when the issue was filed: its "today") and 32 (now the default);
- per scene, what shadow cones do (counters.by_kind.shadow, counters.shadows) and the cost
  of a shadow cone over a shadow ray, from render times less the --no-shadows time.

Relative RMSE: the RMSE over R, G, B (`conetrace compare --json`) over the reference's mean
R, G, B (`oiiotool --printstats`). References are cached in out/bench/shadow_refs/, keyed by
a hash of the scene file, the binary and the settings.

    python3 tools/bench/shadows.py [--res 512] [--repeat 3] [--spps 4,16,64,256,1024] [--ray-shadow-rays 1,4]
                                   [--ref-spp 1024] [--ref-shadow-rays 16] [--checker] [--teapot-ref-spp 1024]
                                   [--counts-scenes figure2,teapot,balls,six_spheres] [--json FILE]
"""
import argparse
import hashlib
import json
import math
import subprocess
import tempfile
from pathlib import Path

from benchlib import BIN, ROOT, SHARED, Table, add_json_option, best_of, binary_hash, emit, machine

FIGURE2 = ROOT / "scenes" / "figure2.json"
REF_CACHE = ROOT / "out" / "bench" / "shadow_refs"
PLAIN = "[0.75,0.75,0.75]"
COUNT_SCENES = {"figure2": FIGURE2, "teapot": SHARED / "spd" / "teapot.nff", "balls": SHARED / "spd" / "balls.nff",
                "six_spheres": ROOT / "scenes" / "six_spheres.json"}


def render(scene, image, *args):
    """Renders to `image` and returns the stats JSON."""
    stats = Path(str(image) + ".stats.json")
    cmd = [str(BIN), "render", str(scene), "-o", str(image), "--stats", str(stats), "-q", *map(str, args)]
    subprocess.run(cmd, check=True, capture_output=True, text=True)
    return json.loads(stats.read_text())


def reference(scene, res, *args):
    """The reference image of `scene` at `res` rendered with `args`, from the cache if there."""
    key = hashlib.sha256(Path(scene).read_bytes() + binary_hash(BIN).encode() +
                         " ".join([res, *map(str, args)]).encode()).hexdigest()[:16]
    path = REF_CACHE / f"{Path(scene).stem}_{key}.exr"
    if not path.is_file():
        REF_CACHE.mkdir(parents=True, exist_ok=True)
        partial = path.with_suffix(".rendering.exr")
        # Past --max-rays' default (a guard against renders of hours asked by mistake).
        stats = render(scene, partial, "--res", res, *args, "--max-rays", 2**62)
        Path(str(partial) + ".stats.json").rename(str(path) + ".stats.json")
        partial.rename(path)
        print(f"reference {path.name}: {stats['time']['render_s']:.0f} s", flush=True)
    return path


def rgb_mean(image):
    """The mean of R, G and B over the image (oiiotool --printstats; R, G, B come first)."""
    out = subprocess.run(["oiiotool", str(image), "--printstats"], check=True, capture_output=True, text=True).stdout
    avg = next(line for line in out.splitlines() if "Stats Avg:" in line)
    return sum(float(v) for v in avg.split(":", 1)[1].split()[:3]) / 3


def errors(image, ref, ref_mean, d):
    """(relative RMSE, mean absolute error) over R, G, B of `image` against `ref`."""
    j = Path(d) / "cmp.json"
    subprocess.run([str(BIN), "compare", str(image), str(ref), "--channels", "RGB", "--json", str(j)], check=True,
                   capture_output=True, text=True)
    m = json.loads(j.read_text())
    rmse = (sum(v["rmse"] ** 2 for v in m.values()) / len(m)) ** 0.5
    return rmse / ref_mean, sum(v["mean_abs"] for v in m.values()) / len(m)


def timed_renders(repeat, scene, d, configs):
    """Best of `repeat` renders of each config (name -> args), each to its own image in d."""
    runs = {name: (lambda name=name, args=args: render(scene, Path(d) / f"{name}.exr", *args))
            for name, args in configs.items()}
    return best_of(repeat, runs)


def render_s(stats):
    return stats["time"]["render_s"]


def figure2_table(a, d):
    res = f"{a.res}x{a.res}"
    # Cone mode point-samples the board's texture at each hit's representative point (the
    # level-of-detail issue filters it), ray mode averages it over the pixel: with the
    # checks, aliasing would dominate an error meant to measure shadows.
    board = [] if a.checker else ["-D", f"light_squares={PLAIN}", "-D", f"dark_squares={PLAIN}"]
    ref_args = [*board, "--mode", "ray", "--spp", a.ref_spp, "--shadow-rays", a.ref_shadow_rays]
    ref = reference(FIGURE2, res, *ref_args)
    ref_mean = rgb_mean(ref)
    ref_s = json.loads(Path(str(ref) + ".stats.json").read_text())["time"]["render_s"]
    configs = {"cone": ["--res", res], "cone_ray1": ["--res", res, "--shadow", "ray"],
               "cone_ray16": ["--res", res, "--shadow", "ray", "--shadow-rays", 16]}
    for rays in a.ray_shadow_rays:
        for spp in a.spps:
            configs[f"ray_{spp}_{rays}"] = ["--res", res, "--mode", "ray", "--spp", spp, "--shadow-rays", rays]
    best = timed_renders(a.repeat, FIGURE2, d, {name: [*board, *args] for name, args in configs.items()})
    t = Table("figure2", f"figure2 at {a.res}x{a.res}" +
              ("" if a.checker else f", both board colours {PLAIN} (the checks are point-sampled in cone mode)") +
              f", against ray mode at {a.ref_spp} spp x {a.ref_shadow_rays} shadow rays per hit (rendered in "
              f"{ref_s:.0f} s; the issue's 4,096 x 256 would take about {ref_s * 4096 * 257 / (a.ref_spp * (a.ref_shadow_rays + 1)) / 3600:.0f} h "
              f"here), best of {a.repeat}",
              [("mode", ""), ("shadows", ""), ("spp", ""), ("shadow rays", ""), ("render s", "{:.3f}"),
               ("rel RMSE", "{:.4f}"), ("mean abs err", "{:.5f}")])
    rows = [("cone", "cone", "cone", 1, None), ("cone_ray1", "cone", "ray", 1, 1), ("cone_ray16", "cone", "ray", 1, 16)]
    rows += [(f"ray_{spp}_{rays}", "ray", "ray", spp, rays) for rays in a.ray_shadow_rays for spp in a.spps]
    for name, mode, shadows, spp, rays in rows:
        rel, mean_abs = errors(Path(d) / f"{name}.exr", ref, ref_mean, d)
        t.add(mode, shadows, spp, rays, render_s(best[name]), rel, mean_abs)
    return t, {"reference": ref_args, "reference_mean": ref_mean, "reference_s": ref_s}


def diffuse_teapot(d):
    """../shared/spd/teapot.nff with every `f` line's Ks 0 and a black background."""
    return diffuse_nff(SHARED / "spd" / "teapot.nff", d)


def diffuse_nff(source, d):
    """An NFF scene with every `f` line's Ks 0 and a black background, as d/STEM_diffuse.nff
    (peer_equal_error.py makes the SPD balls so too)."""
    out = []
    for line in Path(source).read_text().splitlines():
        words = line.split()
        if words[:1] == ["f"]:
            words[5] = "0"  # f r g b Kd Ks shine T ior
            line = " ".join(words)
        elif words[:1] == ["b"]:
            line = "b 0 0 0"
        out.append(line)
    path = Path(d) / f"{Path(source).stem}_diffuse.nff"
    path.write_text("\n".join(out) + "\n")
    return path


def teapot_table(a, d):
    scene = diffuse_teapot(d)
    res = f"{a.res}x{a.res}"
    ref = reference(scene, res, "--mode", "ray", "--spp", a.teapot_ref_spp)
    ref_mean = rgb_mean(ref)
    # The "today" is --shadow ray at the hit list it was filed with, 8 (now 32).
    rows = [(shadows, k) for shadows in ("ray", "cone") for k in (8, 32)]
    configs = {f"teapot_{s}_{k}": ["--res", res, "--shadow", s, "--hitlist", k] for s, k in rows}
    best = timed_renders(a.repeat, scene, d, configs)
    today = render_s(best["teapot_ray_8"])
    t = Table("teapot", f"SPD teapot made diffuse (Ks 0, black background) at {a.res}x{a.res} against ray mode at "
              f"{a.teapot_ref_spp} spp, best of {a.repeat}",
              [("shadows", ""), ("--hitlist", ""), ("render s", "{:.3f}"), ("time / --shadow ray", "{:.2f}"),
               ("rel RMSE", "{:.4f}"), ("mean abs err", "{:.5f}")])
    for s, k in rows:
        name = f"teapot_{s}_{k}"
        rel, mean_abs = errors(Path(d) / f"{name}.exr", ref, ref_mean, d)
        t.add(s, k, render_s(best[name]), render_s(best[name]) / today, rel, mean_abs)
    return t


def counts_table(a, d):
    t = Table("shadow_counts", f"What shadow cones do, at {a.res}x{a.res}, render times best of {a.repeat}",
              [("scene", ""), ("shadow cones/primary", "{:.2f}"), ("cand/shadow cone", "{:.2f}"),
               ("clear", "{:.3f}"), ("empty culls", "{:.3f}"), ("matched", "{:,}"), ("shadow rays", "{:,}"),
               ("cone s", "{:.3f}"), ("--shadow ray s", "{:.3f}"), ("--no-shadows s", "{:.3f}"),
               ("us/shadow cone", "{:.3f}"), ("us/shadow ray", "{:.3f}"), ("cone/ray", "{:.1f}")])
    for name in a.counts_scenes:
        res = ["--res", f"{a.res}x{a.res}"]
        best = timed_renders(a.repeat, COUNT_SCENES[name], d,
                             {"cone": res, "ray": res + ["--shadow", "ray"], "none": res + ["--no-shadows"]})
        c = best["cone"]["counters"]
        # A scene whose every shadow cone was skipped has no by_kind.shadow.
        shadow, primary, skipped = c["by_kind"].get("shadow", {}), c["by_kind"]["primary"], c["shadows"]
        cones, rays = shadow.get("cones", 0), best["ray"]["counters"]["rays"]["shadow"]
        none = render_s(best["none"])
        # None where nothing was traced or the difference drowns in the timing noise.
        us_cone = 1e6 * (render_s(best["cone"]) - none) / cones if cones and render_s(best["cone"]) > none else None
        us_ray = 1e6 * (render_s(best["ray"]) - none) / rays if rays and render_s(best["ray"]) > none else None
        t.add(name, cones / max(primary["cones"], 1), shadow.get("candidates", 0) / max(cones, 1),
              skipped["clear"] / max(cones, 1), skipped["empty_culls"] / max(cones, 1), skipped["matched"], rays,
              render_s(best["cone"]), render_s(best["ray"]), none, us_cone, us_ray, us_cone / us_ray if us_cone and us_ray else None)
    return t


def loglog(x0, y0, x1, y1, y):
    """x where the line through (x0, y0) and (x1, y1) in log-log reaches y."""
    f = (math.log(y) - math.log(y0)) / (math.log(y1) - math.log(y0))
    return math.exp(math.log(x0) + f * (math.log(x1) - math.log(x0)))


def equal_error(t):
    """Cone mode's error and time against ray mode's (1 shadow ray per hit) on the figure2
    table: the spp at which ray mode's error falls to cone mode's (log-log between the two
    bracketing rows; None outside the measured spps), ray mode's time there (log-log too),
    and ray mode's error and time at 64 spp."""
    rs = [dict(zip(t.names, r)) for r in t.rows]
    cone = next(r for r in rs if r["mode"] == "cone" and r["shadows"] == "cone")
    return equal_error_of(cone, [r for r in rs if r["mode"] == "ray" and r["shadow rays"] == 1])


def equal_error_of(cone, rays):
    """equal_error's figures for one cone-mode row against ray-mode rows (columns "spp",
    "render s" and "rel RMSE"); secondary.py's tables too."""
    ray = sorted(rays, key=lambda r: r["spp"])
    out = {"cone_err": cone["rel RMSE"], "cone_s": cone["render s"], "spp": None, "ray_s": None,
           "below_all": bool(ray) and ray[0]["rel RMSE"] <= cone["rel RMSE"]}
    for r0, r1 in zip(ray, ray[1:]):
        if r0["rel RMSE"] > cone["rel RMSE"] >= r1["rel RMSE"]:
            spp = loglog(r0["spp"], r0["rel RMSE"], r1["spp"], r1["rel RMSE"], cone["rel RMSE"])
            f = math.log(spp / r0["spp"]) / math.log(r1["spp"] / r0["spp"])
            out["spp"], out["ray_s"] = spp, r0["render s"] * (r1["render s"] / r0["render s"]) ** f
            break
    at64 = next((r for r in ray if r["spp"] == 64), None)
    if at64:
        out["ray64_err"], out["ray64_s"] = at64["rel RMSE"], at64["render s"]
    return out


def equal_error_line(e):
    if e["spp"] is None:
        where = ("ray mode's error is below cone mode's at every spp measured" if e["below_all"]
                 else "ray mode does not reach cone mode's error at the spps measured")
    else:
        where = (f"ray mode reaches cone mode's error at {e['spp']:.0f} spp (log-log between the bracketing rows), "
                 f"in {e['ray_s']:.3f} s: cone mode takes {e['cone_s'] / e['ray_s']:.3f} of that time")
    line = f"Cone mode: relative RMSE {e['cone_err']:.4f} in {e['cone_s']:.3f} s; {where}."
    if "ray64_err" in e:
        line += (f" Ray mode at 64 spp: {e['ray64_err']:.4f} in {e['ray64_s']:.3f} s (cone mode's error "
                 f"{e['cone_err'] / e['ray64_err']:.2f}x of it, its time {e['cone_s'] / e['ray64_s']:.3f}x).")
    return line


def teapot_target(t):
    """(whether a shadow-cone row of the teapot table has a relative RMSE ≤ 0.012 at ≤ 1.5x
    the --shadow ray time, a line giving each one's figures)."""
    rs = [dict(zip(t.names, r)) for r in t.rows]
    cones = [r for r in rs if r["shadows"] == "cone"]
    met = any(r["rel RMSE"] <= 0.012 and r["time / --shadow ray"] <= 1.5 for r in cones)
    return met, ("Shadow cones on the diffuse teapot: " +
                 "; ".join(f"--hitlist {r['--hitlist']}: relative RMSE {r['rel RMSE']:.4f} at {r['time / --shadow ray']:.2f}x "
                           "the --shadow ray time" for r in cones) + ".")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ints = lambda s: [int(v) for v in s.split(",") if v]
    p.add_argument("--res", type=int, default=512)
    p.add_argument("--repeat", type=int, default=3, help="best of N for every timed render")
    p.add_argument("--spps", type=ints, default=[4, 16, 64, 256, 1024], help="ray mode's rows on figure2")
    p.add_argument("--ray-shadow-rays", type=ints, default=[1, 4], help="shadow rays per hit of ray mode's rows")
    p.add_argument("--ref-spp", type=int, default=1024)
    p.add_argument("--ref-shadow-rays", type=int, default=16)
    p.add_argument("--checker", action="store_true", help="figure2's board as it is (default: one plain colour)")
    p.add_argument("--teapot-ref-spp", type=int, default=1024)
    p.add_argument("--counts-scenes", type=lambda s: s.split(","), default=list(COUNT_SCENES))
    add_json_option(p)
    a = p.parse_args()
    print(f"machine: {machine()}\nresolution {a.res}x{a.res}, threads all, best of {a.repeat}\n", flush=True)
    with tempfile.TemporaryDirectory() as d:
        figure2, ref = figure2_table(a, d)
        teapot = teapot_table(a, d)
        counts = counts_table(a, d)
    e = equal_error(figure2)
    emit(a, [figure2, teapot, counts], equal_error=e,
         settings={"res": a.res, "repeat": a.repeat, "spps": a.spps, "ray_shadow_rays": a.ray_shadow_rays,
                   "ref_spp": a.ref_spp, "ref_shadow_rays": a.ref_shadow_rays, "teapot_ref_spp": a.teapot_ref_spp,
                   **ref})
    print(equal_error_line(e))
    met, line = teapot_target(teapot)
    print(f"{line} Target ≤ 0.012 at ≤ 1.5x: {'met' if met else 'not met'}.")


if __name__ == "__main__":
    main()
