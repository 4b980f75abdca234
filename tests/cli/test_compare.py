"""conetrace compare: bad inputs exit 2 naming the file, NaN and inf are counted per channel
and exit 3, --channels selects exactly what it names (letters or a comma-separated list),
and two PNGs compare by default on the channels both have."""
import json
import struct

import pytest

from test_bad_input import GOOD_NFF_HEADER

SCENE = GOOD_NFF_HEADER + "s 0 0 0 1\n"


def write_exr(path, width, height, channels):
    """A minimal uncompressed scanline EXR of FLOAT channels: {name: [values, row by row]}."""
    def attr(name, kind, value):
        return name.encode() + b"\0" + kind.encode() + b"\0" + struct.pack("<i", len(value)) + value

    names = sorted(channels)  # OpenEXR stores channels in name order
    chlist = b"".join(n.encode() + b"\0" + struct.pack("<iB3xii", 2, 0, 1, 1) for n in names) + b"\0"
    box = struct.pack("<iiii", 0, 0, width - 1, height - 1)
    header = (b"\x76\x2f\x31\x01" + struct.pack("<i", 2) + attr("channels", "chlist", chlist)
              + attr("compression", "compression", b"\0") + attr("dataWindow", "box2i", box)
              + attr("displayWindow", "box2i", box) + attr("lineOrder", "lineOrder", b"\0")
              + attr("pixelAspectRatio", "float", struct.pack("<f", 1))
              + attr("screenWindowCenter", "v2f", struct.pack("<ff", 0, 0))
              + attr("screenWindowWidth", "float", struct.pack("<f", 1)) + b"\0")
    lines = []
    for y in range(height):
        data = b"".join(struct.pack(f"<{width}f", *channels[n][y * width:(y + 1) * width]) for n in names)
        lines.append(struct.pack("<ii", y, len(data)) + data)
    offset = len(header) + 8 * height
    table = b""
    for line in lines:
        table += struct.pack("<Q", offset)
        offset += len(line)
    path.write_bytes(header + table + b"".join(lines))


def image(value=0.5, **special):
    """A 4x3 RGBA image of `value`, with special values at given pixel indices: R={0: nan}."""
    chans = {n: [value] * 12 for n in "RGBA"}
    for n, where in special.items():
        for i, v in where.items():
            chans[n][i] = v
    return chans


def test_nan_and_inf_are_counted_and_exit_3(run, tmp_path):
    a, b, j = tmp_path / "a.exr", tmp_path / "b.exr", tmp_path / "m.json"
    write_exr(a, 4, 3, image(R={0: float("nan"), 1: float("nan")}, G={5: float("inf")}))
    write_exr(b, 4, 3, image(0.25, G={5: float("-inf"), 6: float("inf")}))
    r = run("compare", a, b, "--json", j)
    assert r.code == 3, r
    assert "NaN or inf in R, G" in r.err and "exit 3" in r.err, r
    rows = {line.split()[0]: line.split()[1:] for line in r.out.splitlines()[1:]}
    assert rows["R"][3:] == ["2", "0", "0", "0"], r.out
    assert rows["G"][3:] == ["0", "0", "1", "2"], r.out
    assert float(rows["R"][2]) == 0.25 and float(rows["B"][0]) == 0.25  # over finite pixels
    m = json.loads(j.read_text())
    assert m["R"]["nan_a"] == 2 and m["R"]["pixels_compared"] == 10
    assert m["G"]["inf_a"] == 1 and m["G"]["inf_b"] == 2 and m["G"]["pixels_compared"] == 10
    assert m["A"]["nan_a"] == m["A"]["inf_b"] == 0 and m["A"]["max_abs"] == 0.25


def test_all_nan_channel_has_null_metrics(run, tmp_path):
    a, b, j = tmp_path / "a.exr", tmp_path / "b.exr", tmp_path / "m.json"
    write_exr(a, 4, 3, image(R={i: float("nan") for i in range(12)}))
    write_exr(b, 4, 3, image())
    r = run("compare", a, b, "--channels", "R", "--json", j)
    assert r.code == 3, r
    assert json.loads(j.read_text())["R"]["rmse"] is None


def test_finite_images_exit_0(run, tmp_path):
    a, b = tmp_path / "a.exr", tmp_path / "b.exr"
    write_exr(a, 4, 3, image(0.5))
    write_exr(b, 4, 3, image(0.75))
    r = run("compare", a, b)
    assert r.code == 0, r
    assert [line.split()[0] for line in r.out.splitlines()[1:]] == ["R", "G", "B", "A"]
    assert all(float(line.split()[3]) == 0.25 for line in r.out.splitlines()[1:])


@pytest.mark.parametrize("channels,needle", [("", "empty"), ("AAAA", "more than once"), ("R,,G", "empty name"),
                                             ("RGBX", "channel X is missing"), ("Z", "channel Z is missing")])
def test_bad_channel_lists(run, tmp_path, channels, needle):
    a = tmp_path / "a.exr"
    write_exr(a, 4, 3, image())
    r = run("compare", a, a, "--channels", channels)
    assert r.code == 2, r
    assert needle in r.err, r
    assert r.out.count("\n") <= 1, "no rows for a list that is refused"


def test_long_channel_names_by_list_or_alone(run, tmp_path):
    a, b = tmp_path / "a.exr", tmp_path / "b.exr"
    (tmp_path / "s.nff").write_text(SCENE)
    assert run("render", tmp_path / "s.nff", "-o", a, "-q").code == 0
    assert run("render", tmp_path / "s.nff", "--res", "16x16", "--accel", "embree-box", "-o", b, "-q").code == 0
    r = run("compare", a, b, "--channels", "count.hits")
    assert r.code == 0 and r.out.splitlines()[1].split()[0] == "count.hits", r
    r = run("compare", a, b, "--channels", "Z,count.hits,A")
    assert r.code == 0, r
    assert [line.split()[0] for line in r.out.splitlines()[1:]] == ["Z", "count.hits", "A"]


def test_two_pngs_compare_the_channels_both_have(run, tmp_path):
    (tmp_path / "s.nff").write_text(SCENE)
    a, b = tmp_path / "a.png", tmp_path / "b.png"
    assert run("render", tmp_path / "s.nff", "-o", a, "-q").code == 0
    assert run("render", tmp_path / "s.nff", "-o", b, "-q", "--coverage", "approx").code == 0
    r = run("compare", a, b)
    assert r.code == 0, r
    assert [line.split()[0] for line in r.out.splitlines()[1:]] == ["R", "G", "B"]
    assert "left out A" in r.err, r
    r = run("compare", a, b, "--channels", "RGBA")  # named explicitly, a missing channel is an error
    assert r.code == 2 and "channel A is missing" in r.err, r


def test_not_an_image_exits_2_naming_it(run, tmp_path):
    bad = tmp_path / "notes.exr"
    bad.write_text("this is not an image\n")
    good = tmp_path / "good.exr"
    write_exr(good, 4, 3, image())
    r = run("compare", good, bad)
    assert r.code == 2, r
    assert str(bad) in r.err and "not an image" in r.err, r


def test_truncated_exr_exits_2_naming_it(run, tmp_path):
    (tmp_path / "s.nff").write_text(SCENE)
    full, cut = tmp_path / "full.exr", tmp_path / "cut.exr"
    assert run("render", tmp_path / "s.nff", "--res", "64x64", "-o", full, "-q").code == 0
    data = full.read_bytes()
    cut.write_bytes(data[:len(data) * 2 // 3])
    r = run("compare", full, cut)
    assert r.code == 2, r
    assert str(cut) in r.err, r


def test_image_over_the_memory_limit(run, tmp_path):
    a = tmp_path / "a.exr"
    write_exr(a, 64, 64, {n: [0.5] * 64 * 64 for n in "RGBA"})
    r = run("compare", a, a, "--max-memory", "32K")
    assert r.code == 2 and "--max-memory" in r.err and str(a) in r.err, r
