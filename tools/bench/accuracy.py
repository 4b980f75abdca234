#!/usr/bin/env python3
"""Image error of cone mode against an area-sampled reference: Embree ray mode at --spp N
(rays spread over each pixel's cone footprint, the same filter as the cone's coverage),
for cone mode as is and with each listed option. Mean absolute and RMS error over RGB and
alpha, from `conetrace compare`, beside render time and the counts that explain it.

    python3 tools/bench/accuracy.py [--scenes tree,rings] [--res 513] [--spp 256]
                                    [--variants="--no-surface-merge;--hitlist 64"] [--json FILE]
"""
import argparse
import json
import subprocess
import tempfile
from pathlib import Path

from benchlib import BIN, SHARED, Table, add_json_option, emit, machine


def run(scene, out, stats, *args):
    cmd = [str(BIN), "render", str(scene), "-o", str(out), "--stats", str(stats), "-q", *args]
    subprocess.run(cmd, check=True, capture_output=True, text=True)
    return json.loads(Path(stats).read_text())


def errors(a, b, channels, d):
    j = Path(d) / "cmp.json"
    subprocess.run([str(BIN), "compare", str(a), str(b), "--channels", channels, "--json", str(j)], check=True,
                   capture_output=True, text=True)
    m = json.loads(j.read_text())
    mean = sum(v["mean_abs"] for v in m.values()) / len(m)
    rms = (sum(v["rmse"] ** 2 for v in m.values()) / len(m)) ** 0.5
    return mean, rms


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--scenes", default="tree,rings")
    p.add_argument("--res", type=int, default=513)
    p.add_argument("--spp", type=int, default=256)
    p.add_argument("--variants", default="--no-surface-merge;--hitlist 64;--no-surface-merge --hitlist 64")
    add_json_option(p)
    a = p.parse_args()
    print(f"machine: {machine()}")
    print(f"resolution {a.res}x{a.res}, reference: --mode ray --spp {a.spp}, threads all\n")
    t = Table("accuracy", f"{a.res}x{a.res} against --mode ray --spp {a.spp}",
              [("scene", ""), ("options", ""), ("render s", "{:.3f}"), ("RGB mean abs err", "{:.5f}"),
               ("RGB rms", "{:.4f}"), ("alpha mean abs err", "{:.5f}"), ("alpha rms", "{:.4f}"), ("K overflows", ""),
               ("shadow rays", ""), ("cov/cone", "{:.2f}")])
    with tempfile.TemporaryDirectory() as d:
        for scene in a.scenes.split(","):
            path = SHARED / "spd" / f"{scene}.nff"
            res = ["--res", f"{a.res}x{a.res}"]
            ref = Path(d) / f"{scene}_ref.exr"
            run(path, ref, Path(d) / "ref.json", *res, "--mode", "ray", "--spp", str(a.spp))
            for variant in [""] + a.variants.split(";"):
                img = Path(d) / f"{scene}_v.exr"
                s = run(path, img, Path(d) / "v.json", *res, *variant.split())
                rgb, rgb_rms = errors(img, ref, "RGB", d)
                alpha, alpha_rms = errors(img, ref, "A", d)
                c = s["counters"]
                t.add(scene, variant or "(default)", s["time"]["render_s"], rgb, rgb_rms, alpha, alpha_rms,
                      c["hitlist_overflows"], c["rays"]["shadow"], c["per_primary_cone"]["coverage_evals"])
    emit(a, [t], settings={"res": a.res, "spp": a.spp})


if __name__ == "__main__":
    main()
