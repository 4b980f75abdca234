#!/usr/bin/env python3
"""Checks that two conetrace builds make the same images and counters, bit for bit.

    python3 tools/bench/compare_builds.py BASE_BIN NEW_BIN [--quick] [--jobs N] [--keep DIR]

Both binaries render scenes/six_spheres.json and every SPD scene (../shared/spd/*.nff)
at 129x129 and 257x257 with every --accel (brute, embree-box, embree-fatray, auto), per
pixel and with --warnock, one thread each (--threads). Brute force on the SPD scenes of
over 2,000 primitives (BRUTE_129_ONLY) renders at 129x129 only: there one render takes
15 s (balls) to 700 s (rings) at 129x129 with one thread on a shared 2-core machine, and
four times that at 257x257. Brute force on rings and tree (BRUTE_SLOWEST: 12 and over 24
minutes a render at 129x129 there) runs only with --all-brute; their other accels run.
A full run is still long (rings takes 80 to 110 s a render with Embree at 129x129);
--base-cache DIR keeps BASE_BIN's renders (keyed by a hash of the binary) so that the
next run against the same base renders only NEW_BIN.

Compared bit for bit: every channel of the EXR (R, G, B, A, Z, every count.* AOV and
warnock.depth; a channel or a size that only one image has is a difference) and every
integer of the --stats JSON outside settings, accel, memory, time and throughput (the
counters, the warnock counts, the scene's primitive counts, the image size). The ratios
derived from counts are not compared (their counts are).

--quick renders six_spheres, tetra (4,096 polygons) and balls-2 (91 spheres) at 129x129
only, every accel, both modes: 24 configurations, 2m48 on a 2-core machine shared with
four other builds (load 12), half of it brute force on tetra.

Prints one row per configuration ("same", or which channels and counters differ and by
how much), then "N configurations, all identical" or "K of N configurations differ", and
exits 1 if anything differs (a render that fails in either build is a difference).
The EXR reader here handles what conetrace writes (scanline, no/RLE/ZIP compression,
half/float/uint channels); it needs no Python packages.
"""
import argparse
import concurrent.futures
import json
import math
import struct
import subprocess
import sys
import tempfile
import time
import zlib
from pathlib import Path

from benchlib import ROOT, SHARED, binary_hash, table

ACCELS = ["brute", "embree-box", "embree-fatray", "auto"]
RESOLUTIONS = [129, 257]
# Scenes whose brute-force render at 257x257 takes over about 30 s (at 129x129 with one
# thread: balls 18 s, tetra 17 s, mount 32 s, gears 101 s, balls-5 197 s, rings 702 s).
BRUTE_129_ONLY = {"balls", "balls-5", "gears", "mount", "rings", "teapot", "tetra", "tree"}
# Scenes whose brute-force render takes over ten minutes even at 129x129.
BRUTE_SLOWEST = {"rings", "tree"}
QUICK_SCENES = ["six_spheres", "tetra", "balls-2"]
# Sections of the stats JSON that hold no counts of the render's work.
NOT_COUNTS = {"settings", "accel", "memory", "time", "throughput"}


def scene_paths():
    paths = {"six_spheres": ROOT / "scenes" / "six_spheres.json"}
    paths.update({p.stem: p for p in sorted((SHARED / "spd").glob("*.nff"))})
    return paths


# ---- EXR reading (OpenEXR 2 single-part scanline files) ----

PIXEL_SIZES = {0: 4, 1: 2, 2: 4}  # uint, half, float
PIXEL_FORMATS = {0: "I", 1: "e", 2: "f"}
LINES_PER_CHUNK = {0: 1, 1: 1, 2: 1, 3: 16}  # none, RLE, ZIPS, ZIP


class Exr:
    """Channels (name, pixel type) in file order, the data window's size, and the raw
    chunks; values are decoded only where two files differ."""

    def __init__(self, path):
        data = Path(path).read_bytes()
        if data[:4] != b"\x76\x2f\x31\x01":
            raise ValueError(f"{path}: not an OpenEXR file")
        if struct.unpack_from("<I", data, 4)[0] & ~0xFF:
            raise ValueError(f"{path}: tiled, deep or multi-part EXR (not written by conetrace)")
        attrs, pos = {}, 8
        while data[pos] != 0:
            name_end = data.index(b"\0", pos)
            type_end = data.index(b"\0", name_end + 1)
            size = struct.unpack_from("<i", data, type_end + 1)[0]
            attrs[data[pos:name_end].decode()] = data[type_end + 5:type_end + 5 + size]
            pos = type_end + 5 + size
        pos += 1
        self.channels, chlist, c = [], attrs["channels"], 0
        while chlist[c] != 0:
            end = chlist.index(b"\0", c)
            pixel_type, _, xs, ys = struct.unpack_from("<iB3xii", chlist, end + 1)
            if (xs, ys) != (1, 1) or pixel_type not in PIXEL_SIZES:
                raise ValueError(f"{path}: channel {chlist[c:end].decode()} is subsampled or of unknown type")
            self.channels.append((chlist[c:end].decode(), pixel_type))
            c = end + 17
        self.compression = attrs["compression"][0]
        if self.compression not in LINES_PER_CHUNK:
            raise ValueError(f"{path}: compression {self.compression} is not read here")
        x0, y0, x1, y1 = struct.unpack("<4i", attrs["dataWindow"])
        self.width, self.height = x1 - x0 + 1, y1 - y0 + 1
        lines = LINES_PER_CHUNK[self.compression]
        count = (self.height + lines - 1) // lines
        offsets = struct.unpack_from(f"<{count}Q", data, pos)
        self.chunks = []
        for off in offsets:
            y, size = struct.unpack_from("<ii", data, off)
            self.chunks.append((y - y0, data[off + 8:off + 8 + size]))
        self.chunks.sort(key=lambda chunk: chunk[0])

    def chunk_raw(self, index):
        """The chunk's pixel bytes as OpenEXR lays them out: per line, per channel, per pixel."""
        y, payload = self.chunks[index]
        lines = min(LINES_PER_CHUNK[self.compression], self.height - y)
        raw_size = lines * self.width * sum(PIXEL_SIZES[t] for _, t in self.channels)
        if self.compression == 0 or len(payload) == raw_size:  # stored raw when compression would not shrink it
            return y, lines, payload
        if self.compression == 1:
            packed, out, i = payload, bytearray(), 0
            while i < len(packed):
                run = struct.unpack_from("b", packed, i)[0]
                if run < 0:
                    out += packed[i + 1:i + 1 - run]
                    i += 1 - run
                else:
                    out += packed[i + 1:i + 2] * (run + 1)
                    i += 2
            packed = bytes(out)
        else:
            packed = zlib.decompress(payload)
        # Undo the byte predictor (each byte stored as the difference to the previous one
        # plus 128) and the split of even and odd bytes into two halves.
        deltas = bytearray(packed)
        for i in range(1, len(deltas)):
            deltas[i] = (deltas[i - 1] + deltas[i] - 128) & 0xFF
        half = (len(deltas) + 1) // 2
        raw = bytearray(len(deltas))
        raw[0::2], raw[1::2] = deltas[:half], deltas[half:]
        return y, lines, bytes(raw)

    def channel_bits_and_values(self, name):
        """One channel's pixels in scanline order: (raw bytes of each pixel, value)."""
        offset = 0
        for channel, pixel_type in self.channels:
            if channel == name:
                break
            offset += PIXEL_SIZES[pixel_type]
        size, fmt = PIXEL_SIZES[pixel_type], PIXEL_FORMATS[pixel_type]
        line_size = self.width * sum(PIXEL_SIZES[t] for _, t in self.channels)
        bits, values = [], []
        for index in range(len(self.chunks)):
            _, lines, raw = self.chunk_raw(index)
            for line in range(lines):
                start = line * line_size + offset * self.width
                row = raw[start:start + size * self.width]
                bits += [row[i:i + size] for i in range(0, len(row), size)]
                values += struct.unpack(f"<{self.width}{fmt}", row)
        return bits, values


def compare_exr(path_a, path_b):
    """Differences of two EXRs as short texts; empty when they are the same bit for bit."""
    a, b = Exr(path_a), Exr(path_b)
    if (a.width, a.height) != (b.width, b.height):
        return [f"size {a.width}x{a.height} vs {b.width}x{b.height}"]
    diffs = []
    names_a, names_b = dict(a.channels), dict(b.channels)
    diffs += [f"channel {n} only in base" for n in names_a if n not in names_b]
    diffs += [f"channel {n} only in new" for n in names_b if n not in names_a]
    same_layout = a.channels == b.channels and a.compression == b.compression
    if same_layout and all(ca[1] == cb[1] for ca, cb in zip(a.chunks, b.chunks)):
        return diffs  # equal compressed chunks of the same layout hold equal pixels
    for name in (n for n in names_a if n in names_b):
        bits_a, values_a = a.channel_bits_and_values(name)
        bits_b, values_b = b.channel_bits_and_values(name)
        if names_a[name] != names_b[name]:
            diffs.append(f"{name}: pixel type {names_a[name]} vs {names_b[name]}")
            continue
        differing = [i for i, (x, y) in enumerate(zip(bits_a, bits_b)) if x != y]
        if differing:
            finite = [abs(values_a[i] - values_b[i]) for i in differing
                      if math.isfinite(values_a[i]) and math.isfinite(values_b[i])]
            worst = f"max |d| {max(finite):.3g}" if finite else "non-finite"
            first = differing[0]
            diffs.append(f"{name}: {len(differing)} px, {worst} (first at {first % a.width},{first // a.width}: "
                         f"{values_a[first]!r} vs {values_b[first]!r})")
    return diffs


# ---- stats JSON ----

def counts(stats, prefix=""):
    """Every integer of the stats JSON outside NOT_COUNTS, keyed by its dotted path."""
    out = {}
    for key, value in stats.items():
        path = f"{prefix}{key}"
        if not prefix and key in NOT_COUNTS:
            continue
        if isinstance(value, dict):
            out.update(counts(value, path + "."))
        elif isinstance(value, int) and not isinstance(value, bool):
            out[path] = value
    return out


def compare_stats(path_a, path_b):
    a = counts(json.loads(Path(path_a).read_text()))
    b = counts(json.loads(Path(path_b).read_text()))
    diffs = []
    for key in sorted(a.keys() | b.keys()):
        if key not in b:
            diffs.append(f"{key} only in base")
        elif key not in a:
            diffs.append(f"{key} only in new")
        elif a[key] != b[key]:
            diffs.append(f"{key} {a[key]} vs {b[key]} ({b[key] - a[key]:+d})")
    return diffs


# ---- running ----

def render(binary, scene, res, accel, warnock, threads, out_dir):
    out_dir.mkdir(parents=True, exist_ok=True)
    exr, stats = out_dir / "image.exr", out_dir / "stats.json"
    cmd = [str(binary), "render", str(scene), "--res", f"{res}x{res}", "--accel", accel,
           "--threads", str(threads), "-q", "-o", str(exr), "--stats", str(stats)]
    if warnock:
        cmd.append("--warnock")
    start = time.monotonic()
    proc = subprocess.run(cmd, capture_output=True, text=True)
    seconds = time.monotonic() - start
    if proc.returncode != 0:
        return None, f"exit {proc.returncode}: {proc.stderr.strip()[-300:]} ({' '.join(cmd)})", seconds
    return (exr, stats), None, seconds


def cached_render(binary, scene, res, accel, warnock, threads, out_dir):
    """A render kept from an earlier run of the same binary, else a new one."""
    exr, stats = out_dir / "image.exr", out_dir / "stats.json"
    if exr.is_file() and stats.is_file():
        return (exr, stats), None, 0.0
    return render(binary, scene, res, accel, warnock, threads, out_dir)


def run_config(config, base, new, threads, work, base_cache):
    name, scene, res, accel, warnock = config
    tag = f"{name}-{res}-{accel}-{'warnock' if warnock else 'pixel'}-t{threads}"
    if base_cache:
        base_out, base_err, base_s = cached_render(base, scene, res, accel, warnock, threads, base_cache / tag)
    else:
        base_out, base_err, base_s = render(base, scene, res, accel, warnock, threads, work / tag / "base")
    new_out, new_err, new_s = render(new, scene, res, accel, warnock, threads, work / tag / "new")
    diffs = [f"base {base_err}"] * bool(base_err) + [f"new {new_err}"] * bool(new_err)
    if base_out and new_out:
        try:
            diffs += compare_exr(base_out[0], new_out[0]) + compare_stats(base_out[1], new_out[1])
        except (ValueError, KeyError, struct.error, zlib.error) as e:
            diffs.append(f"unreadable output: {e}")
    return diffs, max(base_s, new_s)


def configs(scenes, quick, all_brute):
    out = []
    for name, path in scenes.items():
        for res in RESOLUTIONS[:1] if quick else RESOLUTIONS:
            for accel in ACCELS:
                if accel == "brute" and res > 129 and name in BRUTE_129_ONLY:
                    continue
                if accel == "brute" and name in BRUTE_SLOWEST and not all_brute:
                    continue
                out += [(name, path, res, accel, warnock) for warnock in (False, True)]
    return out


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("base", type=Path, help="the reference binary")
    p.add_argument("new", type=Path, help="the binary under test")
    p.add_argument("--quick", action="store_true", help=f"{', '.join(QUICK_SCENES)} at 129x129 only")
    p.add_argument("--scenes", help="comma-separated scene names instead (six_spheres, balls, tetra, ...)")
    p.add_argument("--all-brute", action="store_true", help=f"brute force also on {', '.join(sorted(BRUTE_SLOWEST))}")
    p.add_argument("--jobs", type=int, default=2, help="configurations rendered at once (default 2)")
    p.add_argument("--threads", type=int, default=1, help="conetrace --threads of each render (default 1)")
    p.add_argument("--keep", type=Path, help="keep every render in DIR/CONFIG/{base,new}/")
    p.add_argument("--base-cache", type=Path, help="keep BASE_BIN's renders in DIR/HASH/CONFIG/ and reuse them")
    a = p.parse_args()
    for binary in (a.base, a.new):
        if not binary.is_file():
            sys.exit(f"no such binary: {binary}")
    scenes = scene_paths()
    wanted = a.scenes.split(",") if a.scenes else QUICK_SCENES if a.quick else list(scenes)
    unknown = [s for s in wanted if s not in scenes]
    if unknown:
        sys.exit(f"unknown scenes: {', '.join(unknown)} (known: {', '.join(scenes)})")
    todo = configs({s: scenes[s] for s in wanted}, a.quick, a.all_brute)
    skipped = set() if a.all_brute else BRUTE_SLOWEST & set(wanted)
    # The slowest first, so that the last jobs to finish are short ones.
    todo.sort(key=lambda c: (c[3] != "brute", c[1].stat().st_size * -c[2] ** 2))
    print(f"base {a.base}\nnew  {a.new}\n{len(todo)} configurations, {a.jobs} at a time, --threads {a.threads}; "
          f"brute force at 129x129 only on {', '.join(sorted(BRUTE_129_ONLY & set(wanted))) or 'none of these'}"
          f"{'; not at all on ' + ', '.join(sorted(skipped)) if skipped else ''}\n",
          flush=True)
    with tempfile.TemporaryDirectory() as tmp:
        work = a.keep or Path(tmp)
        results = {}
        with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
            base_cache = a.base_cache / binary_hash(a.base) if a.base_cache else None
            futures = {pool.submit(run_config, c, a.base, a.new, a.threads, work, base_cache): c for c in todo}
            for done, future in enumerate(concurrent.futures.as_completed(futures), 1):
                config = futures[future]
                results[config] = future.result()
                diffs, seconds = results[config]
                print(f"[{done}/{len(todo)}] {config[0]} {config[2]} {config[3]} "
                      f"{'warnock' if config[4] else 'pixel'}: {'DIFFERS' if diffs else 'same'} ({seconds:.1f} s)",
                      file=sys.stderr, flush=True)
    rows = []
    for config in sorted(results, key=lambda c: (c[0], c[2], ACCELS.index(c[3]), c[4])):
        name, _, res, accel, warnock = config
        rows.append([name, f"{res}x{res}", accel, "yes" if warnock else "no", "; ".join(results[config][0]) or "same"])
    table(["scene", "res", "accel", "warnock", "result"], rows)
    differing = sum(1 for diffs, _ in results.values() if diffs)
    print()
    print(f"{len(results)} configurations, all identical" if not differing
          else f"{differing} of {len(results)} configurations differ")
    return 1 if differing else 0


if __name__ == "__main__":
    sys.exit(main())
