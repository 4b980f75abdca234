#!/usr/bin/env python3
"""Where conetrace's numbers stop working: renders scenes of growing magnitude with every
--accel (brute, embree-box, embree-fatray, auto), with and without shadows, in cone and ray
mode, with --ray-precision exact and float, and reports for each magnitude whether every
configuration exits 0 (no abort) and renders the same RGBAZ as brute force (compare's rmse 0).

The scenes: twenty ordinary spheres (radius 0.3..0.8 around the origin) beside
  big      one sphere of radius M, its centre 2 M away from the spheres,
  far      one sphere at x = M,
  inside   the camera inside a sphere of radius M (centred on the eye),
  offset   the twenty spheres, the camera and the lights translated by (M, M, M).
Scenes the loader rejects (exit 2) are reported as such: above the documented range
(scenes/FORMAT.md) that is the expected outcome.

  tools/bench/numeric_range.py --conetrace build/bin/conetrace [--cases big,far] [--res 16]
"""
import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path


def spheres(offset=0.0):
    out = []
    for i in range(20):
        x = -3 + (i % 5) * 1.5 + offset
        z = -1.5 + (i // 5) * 1.0 + offset
        out.append({"type": "sphere", "center": [x, 0.5 * (i % 3) + offset, z], "radius": 0.3 + 0.025 * i})
    return out


def scene(case, m):
    off = m if case == "offset" else 0.0
    eye = [off, -12.0 + off, 1.0 + off]
    shapes = spheres(off)
    if case == "big":
        shapes.append({"type": "sphere", "center": [0, 2 * m, 0], "radius": m})
    elif case == "far":
        shapes.append({"type": "sphere", "center": [m, 0, 0], "radius": 1.0})
    elif case == "inside":
        shapes.append({"type": "sphere", "center": eye, "radius": m, "inside_visible": True})
    return {
        "conetrace_scene": 1,
        "camera": {"from": eye, "at": [off, off, off], "fov_deg": 50, "resolution": [16, 16]},
        "background": [0.1, 0.2, 0.3],
        "lights": [{"type": "point", "position": [-5 + off, -10 + off, 8 + off]}],
        "shapes": shapes,
    }


def configs():
    for accel in ("embree-box", "embree-fatray", "auto"):
        for mode in ("cone", "ray"):
            for shadows in (True, False):
                for precision in ("exact", "float"):
                    yield accel, mode, shadows, precision


def render(exe, path, out, res, accel, mode, shadows, precision):
    args = [exe, "render", path, "-o", out, "--res", f"{res}x{res}", "-q", "--accel", accel, "--mode", mode,
            "--ray-precision", precision]
    if mode == "ray":
        args += ["--spp", "4"]
    if not shadows:
        args.append("--no-shadows")
    p = subprocess.run(args, capture_output=True, text=True, timeout=600)
    return p.returncode, p.stderr.strip().splitlines()[-1] if p.stderr.strip() else ""


def same(exe, a, b, tmp):
    j = Path(tmp) / "cmp.json"
    p = subprocess.run([exe, "compare", a, b, "--channels", "RGBAZ", "--json", j], capture_output=True, text=True)
    if p.returncode != 0:
        return False
    metrics = json.loads(j.read_text())
    return all(v["rmse"] == 0 and v["max_abs"] == 0 for v in metrics.values())


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--conetrace", default="build/bin/conetrace")
    ap.add_argument("--cases", default="big,far,inside,offset")
    ap.add_argument("--magnitudes", default="1e3,1e6,1e9,1e12,1e15,1e16,1e17,1e18,1e19,1e20,1e38,1e39,1e100,1e300")
    ap.add_argument("--res", type=int, default=16)
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        for case in a.cases.split(","):
            for m in (float(x) for x in a.magnitudes.split(",")):
                path = Path(tmp) / f"{case}.json"
                path.write_text(json.dumps(scene(case, m)))
                problems = []
                for mode in ("cone", "ray"):
                    for shadows in (True, False):
                        ref = Path(tmp) / f"ref-{mode}-{shadows}.exr"
                        code, msg = render(a.conetrace, path, ref, a.res, "brute", mode, shadows, "exact")
                        if code != 0:
                            problems.append(f"brute {mode} shadows={shadows}: exit {code} {msg}")
                if problems and all("exit 2" in p for p in problems):
                    print(f"{case:7s} {m:8.0e}  rejected: {problems[0].split('exit 2 ', 1)[1][:150]}")
                    continue
                for accel, mode, shadows, precision in configs():
                    out = Path(tmp) / "x.exr"
                    code, msg = render(a.conetrace, path, out, a.res, accel, mode, shadows, precision)
                    tag = f"{accel} {mode} shadows={shadows} {precision}"
                    ref = Path(tmp) / f"ref-{mode}-{shadows}.exr"
                    if code != 0:
                        problems.append(f"{tag}: exit {code} {msg[:100]}")
                    elif ref.exists() and not same(a.conetrace, out, ref, tmp):
                        problems.append(f"{tag}: differs from brute force")
                status = "ok (all identical)" if not problems else f"{len(problems)} problems: " + "; ".join(problems[:3])
                print(f"{case:7s} {m:8.0e}  {status}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
