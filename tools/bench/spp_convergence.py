#!/usr/bin/env python3
"""Does ray mode's error fall steadily with spp? Ray mode is the baseline every benchmark
measures against, so its error against a reference must shrink as its rays grow; a pairing
of the pixel's rays with the light's samples that aliases at some spp shows up here as an
error that rises from one spp to the next.

figure2 with both board colours one plain grey (as shadows.py renders it, so that only the
shadows' sampling is measured) at --res, ray mode at each of --spps with each of
--shadow-rays, against ray mode at --ref-spp x --ref-shadow-rays (shadows.reference, cached
in out/bench/shadow_refs/). Per row: the relative RMSE (shadows.py's: RMSE over R, G, B
over the reference's mean R, G, B), its ratio to the previous spp's (above 1: the error
rose), and the share of the squared error in the penumbra pixels (those hybrid mode's cone
pass marks with the penumbra bit, hybrid.unsure bit 2). --ref-bin renders the reference with
another binary, so that two builds' sweeps can be measured against one reference (a
reference shares the sampling pattern of the binary that renders it).

    .venv/bin/python tools/bench/spp_convergence.py [--res 128] [--spps 8,16,32,64,128,256]
        [--shadow-rays 1,4] [--ref-spp 4096] [--ref-shadow-rays 4] [--ref-bin BIN] [--json FILE]

Needs numpy and the conetrace package (conetrace.read_image) in .venv/; run with python3,
it runs itself again under .venv/bin/python.
"""
import argparse
import sys
import tempfile
from pathlib import Path

from benchlib import rerun_under_venv

try:
    import conetrace
    import numpy as np
except ImportError:
    rerun_under_venv()
    sys.exit("spp_convergence.py: needs numpy and the conetrace package (./tools/test installs them into .venv/)")

import shadows  # noqa: E402
from benchlib import BIN, Table, add_json_option, binary_hash, emit, load_average, machine  # noqa: E402

BOARD = ["-D", f"light_squares={shadows.PLAIN}", "-D", f"dark_squares={shadows.PLAIN}"]
PENUMBRA_BIT = 1 << 2  # kUnsurePenumbra (shading/hybrid_counters.h)


def channels(path, names):
    have, pixels = conetrace.read_image(path)
    return np.stack([pixels[:, :, have.index(n)] for n in names], axis=2).astype(np.float64)


def reference(binary, *args):
    """shadows.reference rendered (and cached, keyed by its hash) by `binary`."""
    saved = shadows.BIN
    shadows.BIN = binary
    try:
        return shadows.reference(*args)
    finally:
        shadows.BIN = saved


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--res", type=int, default=128)
    p.add_argument("--spps", default="8,16,32,64,128,256")
    p.add_argument("--shadow-rays", default="1,4")
    p.add_argument("--ref-spp", type=int, default=4096)
    p.add_argument("--ref-shadow-rays", type=int, default=4)
    p.add_argument("--ref-bin", type=Path, default=BIN, help="the binary that renders the reference (default: CONETRACE_BIN's)")
    add_json_option(p)
    a = p.parse_args()
    spps = [int(v) for v in a.spps.split(",")]
    counts = [int(v) for v in a.shadow_rays.split(",")]
    res = f"{a.res}x{a.res}"
    ref_args = [*BOARD, "--mode", "ray", "--spp", a.ref_spp, "--shadow-rays", a.ref_shadow_rays]
    ref = channels(reference(a.ref_bin, shadows.FIGURE2, res, *ref_args), ["R", "G", "B"])
    mean = float(np.mean(ref))
    t = Table("spp_convergence", f"figure2, board plain {shadows.PLAIN}, at {res}: ray mode against ray mode at "
              f"{a.ref_spp} spp x {a.ref_shadow_rays} shadow rays" +
              ("" if a.ref_bin == BIN else f" rendered by {a.ref_bin}"),
              [("shadow rays", ""), ("spp", ""), ("rel RMSE", "{:.4f}"), ("/ previous spp", "{:.2f}"),
               ("penumbra share", "{:.2f}")])
    with tempfile.TemporaryDirectory() as d:
        hybrid = Path(d) / "hybrid.exr"
        shadows.render(shadows.FIGURE2, hybrid, *BOARD, "--res", res, "--mode", "hybrid")
        penumbra = (channels(hybrid, ["hybrid.unsure"])[:, :, 0].astype(np.uint32) & PENUMBRA_BIT) != 0
        for rays in counts:
            previous = None
            for spp in spps:
                image = Path(d) / f"ray_{spp}_{rays}.exr"
                shadows.render(shadows.FIGURE2, image, *BOARD, "--res", res, "--mode", "ray", "--spp", spp,
                               "--shadow-rays", rays)
                e = np.mean((channels(image, ["R", "G", "B"]) - ref) ** 2, axis=2)
                rel = float(np.sqrt(np.mean(e))) / mean
                t.add(rays, spp, rel, rel / previous if previous else None, float(e[penumbra].sum() / e.sum()))
                previous = rel
    emit(a, [t], reference=[str(v) for v in ref_args], reference_mean=mean, penumbra_pixels=int(penumbra.sum()),
         binary=str(BIN), binary_hash=binary_hash(BIN), reference_binary=str(a.ref_bin),
         reference_binary_hash=binary_hash(a.ref_bin), machine=machine(), load=load_average())


if __name__ == "__main__":
    main()
