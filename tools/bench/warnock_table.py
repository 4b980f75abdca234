#!/usr/bin/env python3
"""What image coherence removes: the Warnock driver's in/out + coverage tests (block level
included) against the per-pixel path with brute force and with Embree culling, and the
wall time of each; six_spheres at several resolutions, then every SPD scene, then the
effect of --warnock-min-block.

    python3 tools/bench/warnock_table.py [--res 256,512,1024] [--spd-res 129] [--min-blocks 1,2,4,8,16,32] [--json FILE]
"""
import argparse

from benchlib import ROOT, SHARED, SPD_SCENES, Table, add_json_option, emit, machine, render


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
    brute = render(scene, *r, "--accel", "brute", "--driver", "pixel", "--no-occlusion-cull")
    w_brute = render(scene, *r, "--accel", "brute", "--warnock", "--no-occlusion-cull")
    embree = render(scene, *r, "--accel", "embree-fatray", "--driver", "pixel")
    w_embree = render(scene, *r, "--accel", "embree-box", "--warnock")
    return brute, w_brute, embree, w_embree


def add_row(table, name, res, brute, wb, embree, we):
    px = res * res
    table.add(name, res, tests(brute) / px, tests(wb) / px, tests(brute) / tests(wb), 1 - tests(wb) / tests(brute),
              tests(embree) / px, tests(we) / px, tests(embree) / tests(we), 1 - tests(we) / tests(embree),
              brute["time"]["render_s"], wb["time"]["render_s"], embree["time"]["render_s"], we["time"]["render_s"])


def coherence_table(key, title):
    return Table(key, title, [
        ("scene", ""), ("res", ""), ("brute tests/px", "{:.2f}"), ("warnock tests/px", "{:.3f}"),
        ("brute / warnock", "{:.1f}"), ("removed vs brute", "{:.4f}"), ("embree tests/px", "{:.2f}"),
        ("warnock(embree root) tests/px", "{:.2f}"), ("embree / warnock", "{:.2f}"), ("removed vs embree", "{:+.3f}"),
        ("brute s", "{:.3f}"), ("warnock s", "{:.3f}"), ("embree s", "{:.3f}"), ("warnock(embree) s", "{:.3f}")])


def min_block_table(scenes, min_blocks):
    t = Table("min_block", "--warnock-min-block at 512x512, brute-force root, shadows off",
              [("scene", ""), ("min block", ""), ("blocks", ""), ("block tests/px", "{:.3f}"),
               ("pixel tests/px", "{:.3f}"), ("brute / warnock", "{:.1f}"), ("warnock s", "{:.3f}")])
    min_blocks = list(min_blocks)
    for scene in scenes:
        brute = render(scene, "--res", "512x512", "--accel", "brute", "--driver", "pixel", "--no-occlusion-cull",
                       "--no-shadows")
        for mb in min_blocks:
            w = render(scene, "--res", "512x512", "--accel", "brute", "--warnock", "--warnock-min-block", mb,
                       "--no-occlusion-cull", "--no-shadows")
            wc = w["warnock"]
            t.add(scene.stem, mb, wc["blocks"], (wc["block_inout_tests"] + wc["block_coverage_evals"]) / 512 ** 2,
                  (wc["pixel_inout_tests"] + wc["pixel_coverage_evals"]) / 512 ** 2, tests(brute) / tests(w),
                  w["time"]["render_s"])
    return t


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--res", default="256,512,1024", help="six_spheres resolutions (empty: none)")
    p.add_argument("--spd-res", type=int, default=129,
                   help="SPD resolution (brute force per pixel at 513x513 takes minutes on the big scenes)")
    p.add_argument("--min-blocks", default="1,2,4,8,16,32", help="empty: no min-block table")
    p.add_argument("--scenes", default=",".join(SPD_SCENES), help="the SPD scenes")
    add_json_option(p)
    a = p.parse_args()
    print(f"machine: {machine()}\n")
    six = ROOT / "scenes" / "six_spheres.json"
    tables = []
    if a.res:
        t = coherence_table("six_spheres", "six_spheres")
        for res in map(int, a.res.split(",")):
            add_row(t, "six_spheres", res, *compare(six, res))
        tables.append(t)
    # Shadows off: the paper's Warnock case counts primary visibility only (and brute-force
    # shadow rays would dominate the brute-force wall times).
    t = coherence_table(f"spd_{a.spd_res}", f"SPD scenes at {a.spd_res}x{a.spd_res}, shadows off")
    for s in a.scenes.split(","):
        add_row(t, s, a.spd_res, *compare(SHARED / "spd" / f"{s}.nff", a.spd_res, ["--no-shadows"]))
    tables.append(t)
    if a.min_blocks:
        tables.append(min_block_table([six, SHARED / "spd" / "teapot.nff"], map(int, a.min_blocks.split(","))))
    emit(a, tables, settings={"res": a.res, "spd_res": a.spd_res, "min_blocks": a.min_blocks})


if __name__ == "__main__":
    main()
