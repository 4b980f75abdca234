"""SIGINT and SIGTERM: a render stops within a second, writes its finished tiles to
NAME.partial.exr (unless --no-partial) and exits 128 + signal; a second signal, or one
during the write phase, exits at once; no temporary is ever left behind."""
import os
import resource
import signal
import subprocess
import time

import pytest

from conftest import ROOT

SCENE = ROOT / "scenes" / "six_spheres.json"
# Slow enough to be interrupted on any machine, small enough to write quickly.
SLOW = ["--res", "1025x1025", "--mode", "ray", "--spp", "256", "--threads", "1", "-q"]


def temporaries(directory):
    return sorted(p.name for p in directory.iterdir() if ".tmp-" in p.name)


def cpu_seconds(pid):
    fields = open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


@pytest.fixture(scope="module")
def startup_cpu(conetrace, tmp_path_factory):
    """CPU seconds of a whole 4x4 render: loading the libraries, the scene, writing."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run([str(conetrace), "render", str(SCENE), "--res", "4x4", "-q", "-o",
                    str(tmp_path_factory.mktemp("startup") / "x.exr")], check=True, capture_output=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime + after.ru_stime) - (before.ru_utime + before.ru_stime)


def start_render(conetrace, startup_cpu, *args, extra_cpu=0.5):
    """Starts a render and returns once it is rendering: once it has used more CPU time
    than a whole tiny render does, plus `extra_cpu` seconds (and the slow renders here take
    a minute of it)."""
    proc = subprocess.Popen([str(conetrace), "render", str(SCENE), *map(str, args)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while cpu_seconds(proc.pid) < 2 * startup_cpu + extra_cpu:
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() < deadline, "the render did not start"
        time.sleep(0.02)
    return proc


def exr_int_attributes(path):
    """The int attributes of an EXR header (OpenEXR's file layout: name, type, size, value)."""
    data = path.read_bytes()[:1 << 16]
    assert data[:4] == b"\x76\x2f\x31\x01", "not an EXR"
    pos, attrs = 8, {}
    while data[pos] != 0:
        name_end = data.index(b"\0", pos)
        type_end = data.index(b"\0", name_end + 1)
        size = int.from_bytes(data[type_end + 1:type_end + 5], "little")
        value = data[type_end + 5:type_end + 5 + size]
        if data[name_end + 1:type_end] == b"int":
            attrs[data[pos:name_end].decode()] = int.from_bytes(value, "little", signed=True)
        pos = type_end + 5 + size
    return attrs


@pytest.mark.parametrize("sig,code", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_signal_stops_the_render_and_writes_the_finished_tiles(conetrace, startup_cpu, tmp_path, sig, code):
    out = tmp_path / "out.exr"
    proc = start_render(conetrace, startup_cpu, *SLOW, "-o", out, "-o", tmp_path / "out.png", "--stats", tmp_path / "s.json")
    proc.send_signal(sig)
    # Generous: the render stops within a second, then the partial image is encoded.
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == code, err
    assert "interrupted" in err, err
    partial = tmp_path / "out.partial.exr"
    assert partial.exists(), err
    attrs = exr_int_attributes(partial)
    assert attrs.get("conetrace:partial") == 1, attrs
    assert attrs["conetrace:pixels_total"] == 1025 * 1025
    assert 0 < attrs["conetrace:pixels_done"] < 1025 * 1025, attrs
    assert f"{attrs['conetrace:pixels_done']} of {1025 * 1025} pixels" in err, err
    # Only the partial: the real outputs would be incomplete.
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.partial.exr"]


def test_partial_beside_the_png_when_there_is_no_exr(conetrace, startup_cpu, tmp_path):
    proc = start_render(conetrace, startup_cpu, *SLOW, "-o", tmp_path / "view.png")
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == 130, err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["view.partial.exr"]


def test_deep_output_gets_a_deep_partial(conetrace, startup_cpu, tmp_path):
    # Cone mode (deep output needs it), slow enough on one thread (about 5 CPU seconds of
    # rendering); K = 2 keeps the deep samples' memory bound small. The 4097x4097 film and
    # the deep arena take a fraction of a second to set up before the first tile is done:
    # the signal comes 2 CPU seconds in, when tiles are done and most are not.
    proc = start_render(conetrace, startup_cpu, "--res", "4097x4097", "--threads", "1", "--hitlist", "2", "-q",
                        "-o", tmp_path / "out.deep.exr", extra_cpu=2.0)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    partial = tmp_path / "out.deep.partial.exr"
    assert sorted(p.name for p in tmp_path.iterdir()) == [partial.name]
    attrs = exr_int_attributes(partial)
    assert attrs.get("conetrace:partial") == 1, attrs
    assert 0 < attrs["conetrace:pixels_done"] < 4097 * 4097, attrs
    assert b"deepscanline" in partial.read_bytes()[:1 << 12]


def test_no_partial(conetrace, startup_cpu, tmp_path):
    proc = start_render(conetrace, startup_cpu, *SLOW, "--no-partial", "-o", tmp_path / "out.exr")
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == 130, err
    assert list(tmp_path.iterdir()) == []


def test_second_signal_exits_at_once(conetrace, startup_cpu, tmp_path):
    # A 2049x2049 partial takes a while to encode: the second signal cuts that short.
    proc = start_render(conetrace, startup_cpu, "--res", "2049x2049", "--mode", "ray", "--spp", "64", "--threads", "1", "-q",
                        "-o", tmp_path / "out.exr")
    proc.send_signal(signal.SIGINT)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == 130, err
    assert temporaries(tmp_path) == []


def test_signal_during_the_write_phase_leaves_old_outputs_and_no_temporary(conetrace, tmp_path):
    """2049x2049 EXR and PNG over old files: the signal arrives while the EXR's temporary
    exists (the directory is watched for it); the old files must survive whole."""
    old = {"out.exr": b"old exr", "out.png": b"old png"}
    for attempt in range(3):
        for name, data in old.items():
            (tmp_path / name).write_bytes(data)
        proc = subprocess.Popen([str(conetrace), "render", str(SCENE), "--res", "2049x2049", "-q",
                                 "-o", str(tmp_path / "out.exr"), "-o", str(tmp_path / "out.png")],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        caught = []
        while proc.poll() is None and not caught:
            caught = temporaries(tmp_path)
            if caught:
                proc.send_signal(signal.SIGINT)
            time.sleep(0.001)
        _, err = proc.communicate(timeout=60)
        if not caught:
            assert proc.returncode == 0, err
            continue  # finished between two looks: try again
        assert proc.returncode == 130, err
        assert temporaries(tmp_path) == []
        # The EXR is written first: caught during its write, both old files survive.
        untouched = ["out.exr", "out.png"] if ".out.exr." in caught[0] else ["out.png"]
        for name in untouched:
            assert (tmp_path / name).read_bytes() == old[name], name
        return
    pytest.fail("the temporary was never seen in three renders")
