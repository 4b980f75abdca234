#!/usr/bin/env python3
"""Issue 18's peer: time to equal error of conetrace's cone mode against Mitsuba 3, each
renderer against its own converged render, in one run on one machine.

Per scene (default: six_spheres, figure2, figure3, the SPD teapot and balls), made diffuse
as tools/bench/shadows.py makes the teapot (no highlight, mirror or glass, black background,
every light casting shadows; the boards of figure2 and figure3 one plain grey unless
--checker, as in shadows.py and secondary.py: cone mode point-samples the checks), at --res.
figure3's mirror balls keep their mirrors (reflect 0.8, spreads 0, 0.2, 0.4 rad): both
renderers follow one reflection (ours --bounces 1, the one option off its default, which
is 0 and would show no mirror; Mitsuba's path integrator at max_depth 3: eye, ball, what
the ball reflects, the light). Mitsuba's path integrator then also follows what ours has
no path for, at the same depth: light off the balls onto the board (caustics: diffuse
board, mirror ball, light) and the balls' diffuse part (kd 0.1) lighting the board; and it
sees the light sphere in the mirrors pi times brighter than ours (its emitter carries our
lights' pi, mitsuba_peer.py). Each renderer measures against its own converged render,
so these change what converges, not the measure.
- conetrace: cone mode with default options, best of --repeat, and ray mode at --ray-spps,
  against ray mode at --ref-spp (x --ref-shadow-rays per spherical light), cached in
  out/bench/shadow_refs/ by shadows.reference (the key: scene file, binary, settings);
- Mitsuba 3 (tools/bench/mitsuba_peer.py's translation; llvm_ad_rgb, stratified sampler,
  box filter, direct integrator with emitter samples only, path for figure3, each light
  rendered alone and the images summed, so that it pays no light-selection noise) at
  --mitsuba-spps against
  its own render at --mitsuba-ref-spp; render time only (mi.render until the image is in
  memory, summed over the lights), best of --repeat, after an untimed warm-up render at the
  same spp, so that the JIT's compile is excluded (scene loading is excluded too). Renders
  above --chunk spp run as renders of --chunk spp with different seeds, averaged (one
  wavefront of 512 x 512 x 1,024 samples would not fit in memory).
Relative RMSE: the RMSE over R, G, B over the reference's mean R, G, B. The equal-error
time of a sampling renderer is its time interpolated in log-log between the two rows
whose errors bracket cone mode's (shadows.equal_error_of); the speedup is that time over
cone mode's. --plot writes error against time per scene, both renderers and our ray mode,
log-log (peer_plot.py, which also redraws it from the --json file).

    .venv/bin/python tools/bench/peer_equal_error.py [--scenes six_spheres,figure2,figure3,teapot,balls]
        [--res 512] [--repeat 3] [--mitsuba-spps 1,4,16,64,256] [--mitsuba-ref-spp 1024]
        [--ray-spps 1,4,16,64,256] [--ref-spp 1024] [--ref-shadow-rays 4] [--spheres shapes|mesh]
        [--checker] [--plot FILE.png] [--json FILE]

Needs the conetrace package and mitsuba in .venv/ (`.venv/bin/pip install mitsuba`; see
mitsuba_peer.py); run with python3, it runs itself again under .venv/bin/python, and exits
with a message saying how to install what is missing.
"""
import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

from benchlib import rerun_under_venv

try:
    import conetrace
    import mitsuba  # noqa: F401
except ImportError:
    rerun_under_venv()
    try:
        import conetrace  # noqa: F401
    except ImportError:
        sys.exit("peer_equal_error.py: the conetrace package is not installed (./tools/test installs it into .venv/)")

import numpy as np  # noqa: E402

import mitsuba_peer as peer  # noqa: E402
import peer_plot  # noqa: E402
import shadows  # noqa: E402
from benchlib import ROOT, SHARED, Table, add_json_option, emit, machine  # noqa: E402

SCENES = {"six_spheres": ROOT / "scenes" / "six_spheres.json", "figure2": ROOT / "scenes" / "figure2.json",
          "figure3": ROOT / "scenes" / "figure3.json", "glass": ROOT / "scenes" / "glass.json"}
# Scenes whose mirrors stay, with the reflections both renderers follow (ours --bounces N,
# Mitsuba's path integrator max_depth N + 2); the rest are made wholly diffuse.
MIRRORS = {"figure3": 1}
# Scenes whose board is a checker (params light_squares, dark_squares), made one grey.
CHECKERED = ("figure2", "figure3")


def diffuse_scene(name, a, d):
    """The scene file made diffuse (in d) and its dict: SPD scenes through shadows.diffuse_nff
    (the teapot's file is then byte for byte shadows.py's, so its cached reference serves),
    JSON scenes through their dict (peer.diffuse, mirrors kept in MIRRORS) written as JSON."""
    if name in SCENES:
        defines = {} if a.checker or name not in CHECKERED else {"light_squares": [0.75] * 3, "dark_squares": [0.75] * 3}
        loaded = conetrace.load(SCENES[name], defines) if defines else conetrace.load(SCENES[name])
        scene = peer.diffuse(loaded.to_dict(), keep_mirrors=name in MIRRORS)
        path = Path(d) / f"{name}_diffuse.json"
        path.write_text(json.dumps(scene, indent=1) + "\n")
    else:
        path = shadows.diffuse_nff(SHARED / "spd" / f"{name}.nff", d)
        scene = peer.diffuse(conetrace.load(path).to_dict())
    scene["camera"]["resolution"] = [a.res, a.res]
    return path, scene


def has_sphere_lights(scene):
    return any(light["type"] == "sphere" for light in scene.get("lights", []))


def read_rgb(path):
    names, pixels = conetrace.read_image(path)
    return np.stack([pixels[:, :, names.index(c)] for c in "RGB"], axis=2).astype(np.float64)


def ours(name, path, scene, a, d):
    """conetrace's rows: cone mode (the first) and ray mode at each spp, with their errors."""
    res = f"{a.res}x{a.res}"
    shadow = ["--shadow-rays", a.ref_shadow_rays] if has_sphere_lights(scene) else []
    bounces = ["--bounces", MIRRORS[name]] if name in MIRRORS else []
    ref = read_rgb(shadows.reference(path, res, *bounces, "--mode", "ray", "--spp", a.ref_spp, *shadow))
    configs = {"cone": ["--res", res, *bounces]}
    configs.update({f"ray_{spp}": ["--res", res, *bounces, "--mode", "ray", "--spp", spp] for spp in a.ray_spps})
    best = shadows.timed_renders(a.repeat, path, d, configs)
    rows = []
    for key, stats in best.items():
        err = peer.rel_rmse(read_rgb(Path(d) / f"{key}.exr"), ref)
        rows.append({"renderer": "conetrace", "mode": "cone" if key == "cone" else "ray",
                     "spp": None if key == "cone" else int(key.split("_")[1]), "render s": stats["time"]["render_s"],
                     "rel RMSE": err})
    return rows


def mitsuba_render(scenes, spp, chunk, seed):
    """The passes' summed image at `spp` (in renders of at most `chunk` spp) and its seconds."""
    if spp <= chunk:
        return peer.render_passes(scenes, spp, seed)
    total, seconds, n = 0.0, 0.0, spp // chunk
    for k in range(n):
        image, s = peer.render_passes(scenes, chunk, seed * 100003 + k)
        total, seconds = total + image, seconds + s
    return total / n, seconds


def theirs(name, scene, a):
    """Mitsuba's rows at each spp against its own render at --mitsuba-ref-spp; its facts."""
    t0 = time.perf_counter()
    translation = peer.Translation(scene, spheres=a.spheres, bounces=MIRRORS.get(name, 0))
    scenes = translation.scenes(1)
    load_s = time.perf_counter() - t0
    ref, ref_s = mitsuba_render(scenes, a.mitsuba_ref_spp, a.chunk, seed=1)
    rows = []
    for spp in a.mitsuba_spps:
        mitsuba_render(scenes, spp, a.chunk, seed=2)  # the warm-up: compiles this spp's kernels
        best, image = None, None
        for r in range(a.repeat):
            img, s = mitsuba_render(scenes, spp, a.chunk, seed=3 + r)
            if image is None:
                image = img
            best = s if best is None else min(best, s)
        rows.append({"renderer": "mitsuba", "mode": translation.integrator, "spp": spp, "render s": best,
                     "rel RMSE": peer.rel_rmse(image, ref)})
    facts = {"passes": len(scenes), "load_s": load_s, "reference_s": ref_s, "integrator": translation.integrator,
             "max_depth": translation.bounces + 2 if translation.integrator == "path" else None}
    return rows, facts


def equal_error(cone, rows):
    """A sampling renderer's spp and time at cone mode's error (shadows.equal_error_of) and
    the speedup; where its error is below cone mode's at its fewest spp, that row's time,
    a bound (note "<="); where above at its most, none (note ">")."""
    e = shadows.equal_error_of(cone, rows)
    out = {"spp": e["spp"], "s": e["ray_s"], "note": ""}
    if e["below_all"]:
        first = min(rows, key=lambda r: r["spp"])
        out.update(spp=first["spp"], s=first["render s"], note=f"<=: below at {first['spp']} spp")
    elif e["spp"] is None:
        out["note"] = f">: above at {max(r['spp'] for r in rows)} spp"
    out["speedup"] = out["s"] / cone["render s"] if out["s"] else None
    return out


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ints = lambda s: [int(v) for v in s.split(",") if v]
    p.add_argument("--scenes", type=lambda s: s.split(","),
                   default=["six_spheres", "figure2", "figure3", "teapot", "balls"],
                   help="scenes/NAME.json (six_spheres, figure2, figure3, glass) or ../shared/spd/NAME.nff")
    p.add_argument("--res", type=int, default=512)
    p.add_argument("--repeat", type=int, default=3, help="best of N for every timed render")
    p.add_argument("--mitsuba-spps", type=ints, default=[1, 4, 16, 64, 256],
                   help="Mitsuba's rows (squares: its stratified sampler rounds up to one)")
    p.add_argument("--mitsuba-ref-spp", type=int, default=1024)
    p.add_argument("--chunk", type=int, default=64, help="Mitsuba renders above this spp run in parts of it")
    p.add_argument("--ray-spps", type=ints, default=[1, 4, 16, 64, 256], help="our ray mode's rows")
    p.add_argument("--ref-spp", type=int, default=1024, help="our reference: ray mode at this spp")
    p.add_argument("--ref-shadow-rays", type=int, default=4, help="... and these shadow rays per spherical light")
    p.add_argument("--spheres", choices=["shapes", "mesh"], default="shapes", help="Mitsuba's spheres (mitsuba_peer.py)")
    p.add_argument("--checker", action="store_true",
                   help="the boards of figure2 and figure3 as they are (default: one plain grey)")
    p.add_argument("--plot", type=Path, metavar="FILE", help="error against time per scene, log-log (PNG or SVG)")
    p.add_argument("--variant", default="llvm_ad_rgb")
    add_json_option(p)
    a = p.parse_args()
    for name in a.scenes:
        if name not in SCENES and not (SHARED / "spd" / f"{name}.nff").is_file():
            sys.exit(f"peer_equal_error.py: no scene {name!r} (scenes: {', '.join(SCENES)} or ../shared/spd/NAME.nff)")
    variant = peer.import_mitsuba(a.variant)
    print(f"machine: {machine()}\nresolution {a.res}x{a.res}, threads all, best of {a.repeat}, Mitsuba {variant}\n",
          flush=True)
    summary = Table("peer_equal_error", f"Time to equal error at {a.res}x{a.res}, each renderer against its own "
                    f"converged render (conetrace: ray mode at {a.ref_spp} spp; Mitsuba {variant}: {a.mitsuba_ref_spp} "
                    "spp), render time only, best of " + str(a.repeat),
                    [("scene", ""), ("cone rel RMSE", "{:.4f}"), ("cone s", "{:.3f}"), ("Mitsuba spp", "{:.1f}"),
                     ("Mitsuba s", "{:.3f}"), ("speedup", "{:.1f}x"), ("ray mode spp", "{:.1f}"), ("ray mode s", "{:.3f}"),
                     ("over ray mode", "{:.1f}x"), ("note", ""), ("Mitsuba passes", ""), ("Mitsuba load s", "{:.2f}")])
    curves = Table("peer_curves", "Every render: error and time per renderer and samples per pixel",
                   [("scene", ""), ("renderer", ""), ("mode", ""), ("spp", ""), ("render s", "{:.3f}"),
                    ("rel RMSE", "{:.4f}")])
    facts = {}
    with tempfile.TemporaryDirectory() as d:
        for name in a.scenes:
            print(f"== {name}", file=sys.stderr, flush=True)
            path, scene = diffuse_scene(name, a, d)
            our_rows = ours(name, path, scene, a, d)
            mitsuba_rows, facts[name] = theirs(name, scene, a)
            for r in our_rows + mitsuba_rows:
                curves.add(name, r["renderer"], r["mode"], r["spp"], r["render s"], r["rel RMSE"])
            cone = our_rows[0]
            m = equal_error(cone, mitsuba_rows)
            ray = equal_error(cone, our_rows[1:])
            facts[name].update(mitsuba=m, ray=ray)
            summary.add(name, cone["rel RMSE"], cone["render s"], m["spp"], m["s"], m["speedup"], ray["spp"],
                        ray["s"], ray["speedup"], m["note"] + ("; ray mode " + ray["note"] if ray["note"] else ""),
                        facts[name]["passes"], facts[name]["load_s"])
    emit(a, [summary, curves], scenes=facts,
         settings={"res": a.res, "repeat": a.repeat, "mitsuba_spps": a.mitsuba_spps, "mitsuba_ref_spp": a.mitsuba_ref_spp,
                   "chunk": a.chunk, "ray_spps": a.ray_spps, "ref_spp": a.ref_spp, "ref_shadow_rays": a.ref_shadow_rays,
                   "spheres": a.spheres, "checker": a.checker, "variant": variant, "mirrors": MIRRORS})
    if a.plot:
        peer_plot.plot(curves, summary, a.plot, f"{a.res}x{a.res}, Mitsuba 3 {variant}")
        print(f"plot: {a.plot}")
    print("Note \"<=\": the renderer's error is below cone mode's at its fewest spp (its time there is a bound); "
          "\">\": above it at its most (no figure).")


if __name__ == "__main__":
    main()
