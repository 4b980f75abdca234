#!/usr/bin/env python3
"""--driver auto against both drivers it chooses between: per scene and resolution, the
render time per pixel (--driver pixel), through Warnock (--driver warnock) and as auto
chose (its estimate included), best of --repeat runs taking turns; and the estimates auto
read (candidates per pixel of Warnock's leaf lists and of per-pixel culling, on a sample
of pixels) with what it chose. Default options otherwise (shadow cones, --accel auto).

    python3 tools/bench/driver_table.py [--res 129,257,513] [--repeat 3] [--json FILE]
"""
import argparse

from benchlib import ROOT, SHARED, SPD_SCENES, Table, add_json_option, best_of, emit, machine, render

OWN_SCENES = ["six_spheres", "figure2", "figure3", "glass"]


def scene_path(name):
    own = ROOT / "scenes" / f"{name}.json"
    return own if own.exists() else SHARED / "spd" / f"{name}.nff"


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--res", default="129,257,513", help="comma-separated square resolutions")
    p.add_argument("--scenes", default=",".join(OWN_SCENES + SPD_SCENES))
    p.add_argument("--repeat", type=int, default=3, help="best of N runs per driver")
    add_json_option(p)
    a = p.parse_args()
    print(f"machine: {machine()}\nbest of {a.repeat}, the three drivers taking turns\n")
    t = Table("driver", f"--driver auto against both drivers, best of {a.repeat}",
              [("scene", ""), ("res", ""), ("pixel s", "{:.4f}"), ("warnock s", "{:.4f}"), ("auto s", "{:.4f}"),
               ("warnock / pixel", "{:.2f}"), ("chosen", ""), ("auto / best", "{:.2f}"),
               ("warnock list", "{:.2f}"), ("pixel list", "{:.2f}"), ("list ratio", "{:.2f}"),
               ("estimate s", "{:.4f}")])
    for res in [int(r) for r in a.res.split(",") if r]:
        for name in a.scenes.split(","):
            args = ["--res", f"{res}x{res}"]
            best = best_of(a.repeat, {d: (lambda d=d: render(scene_path(name), *args, "--driver", d))
                                      for d in ("pixel", "warnock", "auto")})
            px, wk, auto = (best[d]["time"]["render_s"] for d in ("pixel", "warnock", "auto"))
            d = best["auto"]["driver"]
            w_list, p_list = d["warnock_candidates_per_pixel"], d["pixel_candidates_per_pixel"]
            t.add(name, res, px, wk, auto, wk / px, d["chosen"], auto / min(px, wk), w_list, p_list,
                  w_list / p_list if p_list else float("inf"), d["choice_s"])
    emit(a, [t], settings={"res": a.res, "repeat": a.repeat})


if __name__ == "__main__":
    main()
