"""Every input read is bounded: devices and FIFOs are refused, files over the memory limit
(--max-memory) are refused before they are read, and all of it exits 2 at once with the
file's name. Also the text oddities of an input: byte-order marks, very long lines."""
import os
import time

import pytest

from test_bad_input import GOOD_NFF_HEADER, assert_clean_failure, render_file

MINIMAL_JSON = """{
  "conetrace_scene": 1,
  "camera": {"from": [0, -5, 1], "at": [0, 0, 0], "resolution": [16, 16]},
  "lights": [{"type": "point", "position": [-3, -4, 5]}],
  "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 1}]
}
"""


def render_into(run, tmp_path, scene, *extra):
    return run("render", scene, "-o", tmp_path / "out.exr", "--stats", tmp_path / "stats.json", "-q",
               *extra, timeout=20)


@pytest.mark.parametrize("device", ["/dev/zero", "/dev/urandom"])
@pytest.mark.parametrize("suffix", [".nff", ".json", ".obj", ".ply", ".off"])
def test_device_as_scene_is_refused_at_once(run, tmp_path, device, suffix):
    scene = tmp_path / ("device" + suffix)
    scene.symlink_to(device)
    start = time.monotonic()
    r = render_into(run, tmp_path, scene)
    assert time.monotonic() - start < 10, "refused at once, not read until memory runs out"
    assert_clean_failure(r, tmp_path, str(scene), "character device", "not a regular file")


def test_fifo_as_scene_is_refused_without_waiting_for_a_writer(run, tmp_path):
    scene = tmp_path / "pipe.nff"
    os.mkfifo(scene)
    r = render_into(run, tmp_path, scene)
    assert_clean_failure(r, tmp_path, str(scene), "FIFO")


def test_device_as_mesh_of_a_json_scene(run, tmp_path):
    (tmp_path / "zero.obj").symlink_to("/dev/zero")
    scene = tmp_path / "mesh.json"
    scene.write_text(MINIMAL_JSON.replace('"shapes": [', '"shapes": [{"type": "mesh", "file": "zero.obj"}, '))
    r = render_into(run, tmp_path, scene)
    assert_clean_failure(r, tmp_path, "zero.obj", "character device")


def test_directory_as_scene(run, tmp_path):
    scene = tmp_path / "dir.nff"
    scene.mkdir()
    r = render_into(run, tmp_path, scene)
    assert_clean_failure(r, tmp_path, str(scene), "directory")


def test_file_over_the_memory_limit_is_not_read(run, tmp_path):
    scene = tmp_path / "big.nff"
    scene.write_text(GOOD_NFF_HEADER + "s 0 0 0 1\n" * 400)  # about 4 KiB
    r = render_into(run, tmp_path, scene, "--max-memory", "2K")
    assert_clean_failure(r, tmp_path, str(scene), "memory limit of 2.0 KiB", "--max-memory")
    assert render_into(run, tmp_path, scene, "--max-memory", "1G").code == 0


def test_sparse_huge_file_is_refused_by_its_size(run, tmp_path):
    scene = tmp_path / "sparse.obj"
    try:
        with open(scene, "wb") as f:
            f.truncate(1 << 42)  # 4 TiB of holes: no disk used
    except OSError as e:
        pytest.skip(f"this file system cannot hold a sparse 4 TiB file: {e}")
    start = time.monotonic()
    r = render_into(run, tmp_path, scene)
    assert time.monotonic() - start < 10
    assert_clean_failure(r, tmp_path, str(scene), "--max-memory")


@pytest.mark.parametrize("value", ["lots", "0", "-5G", "12Q", "1e30T"])
def test_bad_max_memory(run, tmp_path, value):
    scene = tmp_path / "ok.nff"
    scene.write_text(GOOD_NFF_HEADER + "s 0 0 0 1\n")
    r = render_into(run, tmp_path, scene, "--max-memory", value)
    assert_clean_failure(r, tmp_path, "--max-memory")


def test_compare_refuses_devices_at_once(run, tmp_path):
    (tmp_path / "zero.exr").symlink_to("/dev/zero")
    r = run("compare", tmp_path / "zero.exr", tmp_path / "zero.exr", timeout=20)
    assert r.code == 2, r
    assert "zero.exr" in r.err and "not a regular file" in r.err, r
    r = run("compare", "/dev/zero", "/dev/urandom", timeout=20)
    assert r.code == 2 and "/dev/zero" in r.err, r


# --- text oddities ---

@pytest.mark.parametrize("name,text", [("bom.nff", GOOD_NFF_HEADER + "s 0 0 0 1\n"), ("bom.json", MINIMAL_JSON)])
def test_utf8_byte_order_mark_is_skipped(run, tmp_path, name, text):
    r, _ = render_file(run, tmp_path, name, b"\xef\xbb\xbf" + text.encode())
    assert r.code == 0, r


def test_utf8_byte_order_mark_keeps_columns(run, tmp_path):
    # The column of an error on line 1 is counted as an editor shows it, without the mark.
    r, scene = render_file(run, tmp_path, "bom.json", b"\xef\xbb\xbf[1]\n")
    assert_clean_failure(r, tmp_path, f"{scene}:1:1:")


def test_utf16_byte_order_mark_is_named(run, tmp_path):
    r, scene = render_file(run, tmp_path, "wide.nff", "\ufeffv\n".encode("utf-16-le"))
    assert_clean_failure(r, tmp_path, f"{scene}:1:1", "UTF-16")


def caret_target(err):
    """The echoed line and the character the caret under it points at."""
    lines = err.splitlines()
    for i, line in enumerate(lines[1:], 1):
        if line.strip() == "^":
            return lines[i - 1], lines[i - 1][line.index("^")]
    pytest.fail(f"no caret in\n{err}")


def test_nesting_error_on_a_long_line_shows_the_caret(run, tmp_path):
    text = '{"conetrace_scene": 1, "params": {"deep": ' + "[" * 300 + "]" * 300 + "}}\n"
    r, scene = render_file(run, tmp_path, "deep.json", text)
    assert_clean_failure(r, tmp_path, f"{scene}:1:", "nesting deeper than")
    echoed, target = caret_target(r.err)
    assert target == "[", r.err
    assert echoed.strip().startswith("...") and echoed.endswith("..."), echoed
    assert len(echoed) < 200


def test_error_far_into_a_long_mesh_line_shows_the_token(run, tmp_path):
    text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf " + "1 2 3 " * 2000 + "oops 1\n"
    r, scene = render_file(run, tmp_path, "long.obj", text)
    assert_clean_failure(r, tmp_path, f"{scene}:4:12003:", "'oops'")
    echoed, target = caret_target(r.err)
    assert target == "o" and "oops" in echoed, r.err
