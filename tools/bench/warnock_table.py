#!/usr/bin/env python3
"""What image coherence removes: the Warnock driver's in/out + coverage tests (block level
included) against the per-pixel path with brute force and with Embree culling, and the
wall time of each; six_spheres at several resolutions, then every SPD scene, then the
effect of --warnock-min-block.

    python3 tools/bench/warnock_table.py [--res 256,512,1024] [--spd-res 129] [--min-blocks 1,2,4,8,16,32]
"""
import argparse

from benchlib import ROOT, SHARED, machine, render, table


def tests(stats):
    """Every in/out test and coverage evaluation the run did, block level included."""
    c = stats["counters"]
    return c["inout_tests"] + c["coverage_evals"]


def compare(scene, res, extra=()):
    """Four runs. Coherence alone: brute force per pixel against the Warnock driver over a
    brute-force root, both testing every candidate (--no-occlusion-cull, the paper's setting).
    Against the best per-pixel culling: Embree fat rays per pixel against the Warnock driver
    over an Embree root, both with their defaults."""
    r = ["--res", f"{res}x{res}", *extra]
    brute = render(scene, *r, "--accel", "brute", "--no-occlusion-cull")
    w_brute = render(scene, *r, "--accel", "brute", "--warnock", "--no-occlusion-cull")
    embree = render(scene, *r, "--accel", "embree-fatray")
    w_embree = render(scene, *r, "--accel", "embree-box", "--warnock")
    return brute, w_brute, embree, w_embree


def row(name, res, brute, wb, embree, we):
    px = res * res
    return [name, res, f"{tests(brute) / px:.2f}", f"{tests(wb) / px:.3f}", f"{tests(brute) / tests(wb):.1f}",
            f"{1 - tests(wb) / tests(brute):.4f}", f"{tests(embree) / px:.2f}", f"{tests(we) / px:.2f}",
            f"{tests(embree) / tests(we):.2f}", f"{1 - tests(we) / tests(embree):+.3f}",
            f"{brute['time']['render_s']:.3f}", f"{wb['time']['render_s']:.3f}",
            f"{embree['time']['render_s']:.3f}", f"{we['time']['render_s']:.3f}"]


HEADER = ["scene", "res", "brute tests/px", "warnock tests/px", "brute / warnock", "removed vs brute",
          "embree tests/px", "warnock(embree root) tests/px", "embree / warnock", "removed vs embree",
          "brute s", "warnock s", "embree s", "warnock(embree) s"]


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--res", default="256,512,1024")
    p.add_argument("--spd-res", type=int, default=129,
                   help="SPD resolution (brute force per pixel at 513x513 takes minutes on the big scenes)")
    p.add_argument("--min-blocks", default="1,2,4,8,16,32")
    a = p.parse_args()
    print(f"machine: {machine()}\n")
    six = ROOT / "scenes" / "six_spheres.json"
    rows = [row("six_spheres", res, *compare(six, res)) for res in map(int, a.res.split(","))]
    table(HEADER, rows)
    print()
    # Shadows off: the paper's Warnock case counts primary visibility only (and brute-force
    # shadow rays would dominate the brute-force wall times).
    rows = [row(s, a.spd_res, *compare(SHARED / "spd" / f"{s}.nff", a.spd_res, ["--no-shadows"]))
            for s in ("balls", "gears", "mount", "rings", "teapot", "tetra", "tree")]
    table(HEADER, rows)
    print()
    rows = []
    for scene in (six, SHARED / "spd" / "teapot.nff"):
        brute = render(scene, "--res", "512x512", "--accel", "brute", "--no-occlusion-cull", "--no-shadows")
        for mb in map(int, a.min_blocks.split(",")):
            w = render(scene, "--res", "512x512", "--accel", "brute", "--warnock", "--warnock-min-block", mb,
                       "--no-occlusion-cull", "--no-shadows")
            wc = w["warnock"]
            rows.append([scene.stem, mb, wc["blocks"], f"{(wc['block_inout_tests'] + wc['block_coverage_evals']) / 512 ** 2:.3f}",
                         f"{(wc['pixel_inout_tests'] + wc['pixel_coverage_evals']) / 512 ** 2:.3f}",
                         f"{tests(brute) / tests(w):.1f}", f"{w['time']['render_s']:.3f}"])
    table(["scene", "min block", "blocks", "block tests/px", "pixel tests/px", "brute / warnock", "warnock s"], rows)


if __name__ == "__main__":
    main()
