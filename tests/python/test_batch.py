"""conetrace.batch and a sweep's frames: a batch's frames equal single renders from the same
cameras bit for bit (pixels and counters), the accelerator built once for the path (fat
rays re-aimed at each eye), names from the pattern, bad patterns and cameras refused
before any frame renders, a failing write reported with its frame, and a sweep over an
orbit giving one row and one image per frame. Renders are 24x24 to 48x48; no assertion
times."""
import re
import sqlite3
from pathlib import Path

import numpy as np
import pytest

import conetrace
from conetrace import batch
from conetrace.sweep import SpecError, driver
from conetrace.sweep.local_backend import LocalBackend

ROOT = Path(__file__).resolve().parents[2]
SIX = ROOT / "scenes" / "six_spheres.json"
FIGURE2 = ROOT / "scenes" / "figure2.json"


def orbit6(count=5):
    return batch.orbit(center=[0, 0, 0.9], radius=11.0, height=1.7, count=count)


def single(path, camera, **options):
    scene = conetrace.load(path)
    scene.set_camera(**camera)
    return scene.render(**options)


@pytest.mark.parametrize("path,options", [
    (SIX, {"res": "32x32", "accel": "brute"}),
    (SIX, {"res": "32x32", "accel": "embree-fatray", "warnock": True}),
    (FIGURE2, {"res": "24x24", "accel": "embree-fatray"}),
    (FIGURE2, {"res": "24x24", "accel": "embree-box", "mode": "ray", "spp": 4}),
])
def test_frames_equal_single_renders(path, options):
    cameras = orbit6(4) if path == SIX else batch.orbit(center=[0.3, 0.4, 0.6], radius=9.4, height=4.6, count=4)
    frames = batch.Frames(conetrace.load(path), cameras, **options)
    for i, cam in enumerate(cameras):
        got = frames.render(i)
        want = single(path, cam, **options)
        assert np.array_equal(got.pixels, want.pixels), f"frame {i}"
        assert got.stats["counters"] == want.stats["counters"], f"frame {i}"


def test_the_accelerator_is_built_once_and_fat_rays_follow_the_eye():
    cameras = orbit6(3)
    frames = batch.Frames(conetrace.load(SIX), cameras, res="16x16", accel="embree-fatray")
    stats = [frames.render(i).stats for i in range(3)]
    # Built once, for the path; each frame after it re-aims only the fat rays (their time,
    # not a build, is its build_s), so the counters say the fat rays served the primary cones.
    assert frames._frames.aims >= 2
    assert all(s["counters"] == single(SIX, c, res="16x16", accel="embree-fatray").stats["counters"]
               for s, c in zip(stats, cameras))
    box = batch.Frames(conetrace.load(SIX), cameras, res="16x16", accel="embree-box")
    # The first frame rendered, whichever, carries the one build; the others none.
    builds = [box.render(i).stats["time"]["build_s"] for i in (2, 0, 1)]
    assert builds[0] > 0 and builds[1:] == [0, 0]
    assert box._frames.aims == 0  # nothing of the cone BVH depends on the camera


def test_the_scene_keeps_its_camera():
    scene = conetrace.load(SIX)
    before = scene.camera
    batch.render_frames(scene, orbit6(2), res="16x16", accel="brute")
    assert scene.camera == before


def test_names_from_the_pattern(tmp_path):
    done = batch.render_frames(SIX, orbit6(3), str(tmp_path / "f{frame:03d}.exr"), res="16x16", accel="brute")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["f000.exr", "f001.exr", "f002.exr"]
    assert [f.frame for f in done.frames] == [0, 1, 2]
    assert done.frames_per_second > 0
    assert_file_is(tmp_path / "f002.exr", single(SIX, orbit6(3)[2], res="16x16", accel="brute"))


def assert_file_is(path, image):
    """The EXR holds the image's every channel (OIIO may order them otherwise)."""
    names, pixels = conetrace.read_image(path)
    assert sorted(names) == sorted(image.channels)
    for c, name in enumerate(names):
        assert np.array_equal(pixels[:, :, c], image[name]), name


@pytest.mark.parametrize("pattern,message", [
    ("f.exr", "needs {frame}"),
    ("f{frame}.tif", "must end in .exr or .png"),
    ("f{frame}_{repeat}.exr", "only field is {frame}"),
    ("f{frame:q}.exr", "bad format"),
    ("missing/f{frame}.exr", "does not exist"),
])
def test_a_bad_pattern_fails_before_any_frame(tmp_path, pattern, message):
    rendered = []
    with pytest.raises(ValueError, match=re.escape(message)):
        batch.render_frames(SIX, orbit6(2), str(tmp_path / pattern), res="16x16", accel="brute",
                            on_frame=rendered.append)
    assert rendered == [] and list(tmp_path.iterdir()) == []


def test_a_bad_camera_fails_before_any_frame():
    cameras = orbit6(3)
    cameras[2] = {"from": [0, 0, 1], "at": [0, 0, 1]}
    with pytest.raises(conetrace.UsageError, match="frame 2's camera: from and at are the same point"):
        batch.Frames(conetrace.load(SIX), cameras, res="16x16")
    with pytest.raises(KeyError, match="a frame's resolution is its batch's"):
        batch.Frames(conetrace.load(SIX), [{"resolution": [8, 8]}], res="16x16")


def test_a_failing_write_is_reported_with_its_frame(tmp_path):
    # Frame 1's name is taken by a directory made after the check: its write fails, the
    # frame before it is written whole, no frame after it renders, and nothing is half-written.
    written = []
    pattern = str(tmp_path / "f{frame}.exr")

    def after(result):
        written.append(result.frame)
        if result.frame == 0:
            (tmp_path / "f1.exr").mkdir()
    with pytest.raises(batch.BatchWriteError) as e:
        batch.render_frames(SIX, orbit6(4), pattern, res="16x16", accel="brute", queue=1, on_frame=after)
    assert e.value.frame == 1 and "f1.exr" in str(e.value)
    assert written == [0]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["f0.exr", "f1.exr"]
    assert not (tmp_path / "f2.exr").exists() and not (tmp_path / "f3.exr").exists()


def test_keyframes_interpolate():
    cams = batch.keyframes([{"from": [0, -10, 0], "at": [0, 0, 0]}, {"from": [10, 0, 0], "at": [0, 0, 2]}], 3)
    assert cams[0]["from"] == [0, -10, 0] and cams[2]["from"] == [10, 0, 0]
    assert cams[1]["from"] == [5, -5, 0] and cams[1]["at"] == [0, 0, 1]


FRAMES_SPEC = """\
scenes: [six_spheres.json]
options: {res: 16x16, accel: brute}
frames:
  orbit: {center: [0, 0, 0.9], radius: 11, height: 1.7}
  count: 5
  chunk: 2
images: out/six_{frame:02d}.exr
"""


def test_a_sweep_over_frames_has_a_row_and_an_image_per_frame(tmp_path):
    (tmp_path / "six_spheres.json").write_text(SIX.read_text())
    spec = tmp_path / "spec.yaml"
    spec.write_text(FRAMES_SPEC)
    backend = LocalBackend(jobs=2)
    try:
        s = driver.run(str(spec), backend, show_progress=False)
        again = driver.run(str(spec), backend, show_progress=False)
    finally:
        backend.close()
    assert s["done"] == 5 and s["failed"] == 0 and s["frames_per_second"] > 0
    assert again["ran"] == 0
    with sqlite3.connect(tmp_path / "spec.sqlite") as c:
        got = sorted(c.execute("SELECT json_extract(params, '$.frame'), image, status FROM jobs"))
    assert [r[0] for r in got] == [0, 1, 2, 3, 4] and {r[2] for r in got} == {"done"}
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == [f"six_{i:02d}.exr" for i in range(5)]
    assert_file_is(tmp_path / "out" / "six_03.exr", single(SIX, orbit6(5)[3], res="16x16", accel="brute"))


@pytest.mark.parametrize("frames,message", [
    ("{orbit: {center: [0, 0, 0], radius: 1, height: 0}}", "needs count"),
    ("{count: 3}", "needs one camera path"),
    ("{orbit: {center: [0, 0, 0], height: 0}, count: 3}", "the orbit needs radius"),
    ("{orbit: {center: [0, 0, 0], radius: 1, height: 0, spin: 2}, count: 3}", "unknown key 'spin'"),
    ("{keyframes: [{from: [0, 0, 0]}], count: 3}", "at least 2 keys"),
    ("{orbit: {center: [0, 0, 0], radius: 1, height: 0}, count: 3, chunks: 2}", "did you mean 'chunk'"),
])
def test_bad_frames_fail_at_their_line(tmp_path, frames, message):
    (tmp_path / "six_spheres.json").write_text(SIX.read_text())
    spec = tmp_path / "spec.yaml"
    spec.write_text(f"scenes: [six_spheres.json]\nframes: {frames}\n")
    with pytest.raises(SpecError, match=message) as e:
        driver.plan(str(spec))
    assert str(e.value).startswith(f"{spec}:2:")


def test_a_frames_pattern_needs_the_frame(tmp_path):
    (tmp_path / "six_spheres.json").write_text(SIX.read_text())
    spec = tmp_path / "spec.yaml"
    spec.write_text(FRAMES_SPEC.replace("six_{frame:02d}.exr", "six.exr"))
    with pytest.raises(SpecError, match=r"two jobs would write one image.*\{frame\}"):
        driver.plan(str(spec))


def test_an_image_folder_that_cannot_be_made_fails_before_any_frame(tmp_path):
    (tmp_path / "six_spheres.json").write_text(SIX.read_text())
    (tmp_path / "out").write_text("a file where the images' folder would be")
    spec = tmp_path / "spec.yaml"
    spec.write_text(FRAMES_SPEC)
    backend = LocalBackend(jobs=1)
    try:
        with pytest.raises(SpecError, match="images: cannot make the folder"):
            driver.run(str(spec), backend, show_progress=False)
    finally:
        backend.close()
    with sqlite3.connect(tmp_path / "spec.sqlite") as c:
        assert c.execute("SELECT COUNT(*) FROM jobs").fetchone()[0] == 0


def test_openexr_threads_change_no_byte_of_the_file(tmp_path):
    from conetrace import _conetrace

    image = conetrace.load(SIX).render(res="48x48", accel="brute")
    before = _conetrace.exr_threads()
    try:
        for n in (0, 2):
            _conetrace.set_exr_threads(n)
            assert _conetrace.exr_threads() == n
            image.write(tmp_path / f"t{n}.exr")
    finally:
        _conetrace.set_exr_threads(before)
    assert (tmp_path / "t0.exr").read_bytes() == (tmp_path / "t2.exr").read_bytes()
    with pytest.raises(ValueError):
        _conetrace.set_exr_threads(-1)
