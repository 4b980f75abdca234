#!/usr/bin/env python3
"""Reflected and refracted cones (issue 16): time and error of cone mode's secondary cones
beside ray mode, on figure3 (three mirror balls, spreads 0, 0.2 and 0.4 rad) and the glass
scene (a glass ball and a thick glass slab), both boards one plain grey (cone mode
point-samples textures, which would swamp the error measured here: the level-of-detail
issue), every render with --bounces B.

- cone mode, cone mode with --bounces 0 (no secondary cones: what they add), and ray mode at
  4 to 256 spp (one ray per reflection or refraction), against ray mode with --ref-spp rays
  over the pixel, --ref-bounce-rays rays over each dull reflection's widening and
  --ref-shadow-rays rays toward the light;
- per scene, the secondary cones per primary cone by kind, what culling hands each, and the
  cost of one: the render time less the --bounces 0 time over the secondary cones traced
  (the shadow cones of their hits included).

Errors as tools/bench/shadows.py computes them (relative RMSE over R, G, B, and the mean
absolute error); references cached in out/bench/shadow_refs/ by scene, binary and settings.

    python3 tools/bench/secondary.py [--res 512] [--repeat 3] [--bounces 6] [--spps 4,16,64,256]
                                     [--ref-spp 1024] [--ref-bounce-rays 16] [--ref-shadow-rays 4]
                                     [--scenes figure3,glass] [--json FILE]
"""
import argparse
import tempfile
from pathlib import Path

from benchlib import ROOT, Table, add_json_option, emit, machine
from shadows import equal_error_of, errors, reference, render_s, rgb_mean, timed_renders

SCENES = {"figure3": ROOT / "scenes" / "figure3.json", "glass": ROOT / "scenes" / "glass.json"}
PLAIN = "[0.75,0.75,0.75]"
BOARD = ["-D", f"light_squares={PLAIN}", "-D", f"dark_squares={PLAIN}"]
KINDS = ("reflection", "refraction")


def scene_tables(a, name, d):
    scene, res = SCENES[name], f"{a.res}x{a.res}"
    common = [*BOARD, "--res", res, "--bounces", a.bounces]
    ref_args = [*BOARD, "--bounces", a.bounces, "--mode", "ray", "--spp", a.ref_spp, "--bounce-rays", a.ref_bounce_rays, "--shadow-rays",
                a.ref_shadow_rays]
    ref = reference(scene, res, *ref_args)
    ref_mean = rgb_mean(ref)
    configs = {"cone": common, "cone_flat": [*BOARD, "--res", res, "--bounces", 0]}
    for spp in a.spps:
        # Past --max-rays' default: glass at --bounces 6 splits into 127 rays a path.
        configs[f"ray_{spp}"] = [*common, "--mode", "ray", "--spp", spp, "--max-rays", 2**62]
    best = timed_renders(a.repeat, scene, d, configs)
    t = Table(f"{name}_error", f"{name} at {a.res}x{a.res}, both board colours {PLAIN}, --bounces {a.bounces}, "
              f"against ray mode at {a.ref_spp} spp x {a.ref_bounce_rays} rays per dull reflection x "
              f"{a.ref_shadow_rays} shadow rays, best of {a.repeat}",
              [("mode", ""), ("spp", ""), ("bounces", ""), ("render s", "{:.3f}"), ("rel RMSE", "{:.4f}"),
               ("mean abs err", "{:.5f}")])
    rows = [("cone", "cone", 1, a.bounces), ("cone_flat", "cone", 1, 0)]
    rows += [(f"ray_{spp}", "ray", spp, a.bounces) for spp in a.spps]
    for key, mode, spp, bounces in rows:
        rel, mean_abs = errors(Path(d) / f"{key}.exr", ref, ref_mean, d)
        t.add(mode, spp, bounces, render_s(best[key]), rel, mean_abs)
    c = best["cone"]["counters"]
    primary = c["by_kind"]["primary"]["cones"]
    secondary = sum(c["by_kind"].get(k, {}).get("cones", 0) for k in KINDS)
    extra = render_s(best["cone"]) - render_s(best["cone_flat"])
    counts = {"scene": name, "primary": primary,
              **{f"{k}/primary": c["by_kind"].get(k, {}).get("cones", 0) / max(primary, 1) for k in KINDS},
              **{f"cand/{k}": c["by_kind"].get(k, {}).get("candidates", 0) / max(c["by_kind"].get(k, {}).get("cones", 0), 1)
                 for k in KINDS},
              "converging": c["reflections"]["converging"] + c["refractions"]["converging"],
              "over budget": c["secondary_over_budget"],
              "us/secondary": 1e6 * extra / secondary if secondary and extra > 0 else None}
    return t, counts


def equal_error(t):
    """Cone mode's error and time against ray mode's rows (shadows.equal_error_of)."""
    rs = [dict(zip(t.names, r)) for r in t.rows]
    cone = next(r for r in rs if r["mode"] == "cone" and r["bounces"] != 0)
    return equal_error_of(cone, [r for r in rs if r["mode"] == "ray"])


def target_line(name, e):
    """(whether cone mode reaches ray mode's 64-spp error in at most a tenth of its time, a line)."""
    if "ray64_err" not in e:
        return False, f"{name}: ray mode was not measured at 64 spp."
    ok = e["cone_err"] <= e["ray64_err"] and e["cone_s"] <= 0.1 * e["ray64_s"]
    where = (f"ray mode reaches it at {e['spp']:.0f} spp in {e['ray_s']:.3f} s" if e["spp"] else
             "ray mode is below it at every spp measured" if e["below_all"] else
             "ray mode does not reach it at the spps measured")
    return ok, (f"{name}: cone mode {e['cone_err']:.4f} in {e['cone_s']:.3f} s ({where}); ray mode at 64 spp "
                f"{e['ray64_err']:.4f} in {e['ray64_s']:.3f} s: cone mode's error {e['cone_err'] / e['ray64_err']:.2f}x "
                f"of it in {e['cone_s'] / e['ray64_s']:.3f}x its time.")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ints = lambda s: [int(v) for v in s.split(",") if v]
    p.add_argument("--res", type=int, default=512)
    p.add_argument("--repeat", type=int, default=3, help="best of N for every timed render")
    p.add_argument("--bounces", type=int, default=6)
    p.add_argument("--spps", type=ints, default=[4, 16, 64, 256], help="ray mode's rows")
    p.add_argument("--ref-spp", type=int, default=1024)
    p.add_argument("--ref-bounce-rays", type=int, default=16)
    p.add_argument("--ref-shadow-rays", type=int, default=4)
    p.add_argument("--scenes", type=lambda s: s.split(","), default=list(SCENES))
    add_json_option(p)
    a = p.parse_args()
    print(f"machine: {machine()}\nresolution {a.res}x{a.res}, threads all, best of {a.repeat}\n", flush=True)
    tables, counts = [], []
    with tempfile.TemporaryDirectory() as d:
        for name in a.scenes:
            t, c = scene_tables(a, name, d)
            tables.append(t)
            counts.append(c)
    ct = Table("secondary_counts", f"What secondary cones do, at {a.res}x{a.res}, --bounces {a.bounces}",
               [("scene", ""), ("reflection/primary", "{:.2f}"), ("refraction/primary", "{:.2f}"),
                ("cand/reflection", "{:.1f}"), ("cand/refraction", "{:.1f}"), ("converging", "{:,}"),
                ("over budget", "{:,}"), ("us/secondary", "{:.2f}")])
    for c in counts:
        ct.add(c["scene"], c["reflection/primary"], c["refraction/primary"], c["cand/reflection"],
               c["cand/refraction"], c["converging"], c["over budget"], c["us/secondary"])
    results = {t.key: equal_error(t) for t in tables}
    emit(a, [*tables, ct], equal_error=results,
         settings={"res": a.res, "repeat": a.repeat, "bounces": a.bounces, "spps": a.spps, "ref_spp": a.ref_spp,
                   "ref_bounce_rays": a.ref_bounce_rays, "ref_shadow_rays": a.ref_shadow_rays})
    for key, e in results.items():
        ok, line = target_line(key.removesuffix("_error"), e)
        print(f"{line} Target (a tenth of the 64-spp time at its error): {'met' if ok else 'not met'}.")


if __name__ == "__main__":
    main()
