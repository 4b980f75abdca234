"""Requests for too much fail before allocating, naming the limit and the option that
raises it (--max-memory, --max-rays); a render given a memory limit stays within it."""
import json
import os
import struct
import subprocess
import sys
import time

import pytest

from conftest import ROOT
from test_bad_input import GOOD_NFF_HEADER, assert_clean_failure, render_file


def test_binary_off_header_claiming_a_billion_faces(run, tmp_path):
    data = b"OFF BINARY\n" + struct.pack(">iii", 10**9, 10**9, 0) + bytes(100)
    start = time.monotonic()
    r, scene = render_file(run, tmp_path, "huge.off", data)
    assert time.monotonic() - start < 20, "refused before CGAL allocates by the header"
    assert_clean_failure(r, tmp_path, str(scene), "1000000000 vertices and 1000000000 faces")


def test_binary_off_that_fits_its_header_renders(run, tmp_path):
    data = (b"OFF BINARY\n" + struct.pack(">iii", 3, 1, 0) + struct.pack(">9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
            + struct.pack(">iiiii", 3, 0, 1, 2, 0))
    r, _ = render_file(run, tmp_path, "tri.off", data)
    assert r.code == 0, r


def test_polygon_of_1e8_vertices(run, tmp_path):
    r, scene = render_file(run, tmp_path, "p.nff", GOOD_NFF_HEADER + "p 100000000\n0 0 0\n1 0 0\n0 1 0\n")
    assert_clean_failure(r, tmp_path, f"{scene}:11", "1000000")


def test_cylinders_that_tessellate_beyond_the_limit(run, tmp_path):
    text = GOOD_NFF_HEADER + "".join(f"c 0 0 {i} 1 0 0 {i}.5 1\n" for i in range(3000))
    r, scene = render_file(run, tmp_path, "cyl.nff", text, "--cylinder-segments", "4096", "--max-memory", "64M")
    assert_clean_failure(r, tmp_path, f"{scene}:", "the scene needs about", "memory limit of 64 MiB", "--max-memory")


def test_mesh_estimated_before_cgal_reads_it(run, tmp_path):
    n = 100
    verts = "".join(f"v {x} {y} 0\n" for y in range(n) for x in range(n))
    faces = "".join(f"f {y * n + x + 1} {y * n + x + 2} {(y + 1) * n + x + 2}\n"
                    f"f {y * n + x + 1} {(y + 1) * n + x + 2} {(y + 1) * n + x + 1}\n"
                    for y in range(n - 1) for x in range(n - 1))
    r, scene = render_file(run, tmp_path, "grid.obj", verts + faces, "--max-memory", "2M")
    assert_clean_failure(r, tmp_path, str(scene), "10000 vertices, 19602 faces", "--max-memory")


def test_json_values_beyond_the_limit(run, tmp_path):
    pts = ",".join(f"[{i % 7}, {i % 5}, 0]" for i in range(30000))
    text = ('{"conetrace_scene": 1, "camera": {"from": [0, -5, 1], "at": [0, 0, 0]},\n'
            f'"shapes": [{{"type": "polygon", "vertices": [{pts}]}}]}}\n')
    r, scene = render_file(run, tmp_path, "big.json", text, "--max-memory", "4M")
    assert_clean_failure(r, tmp_path, f"{scene}:2:", "JSON document's values", "--max-memory")


def flake(tmp_path, depth):
    out = tmp_path / f"flake{depth}.nff"
    subprocess.run([sys.executable, str(ROOT / "tools" / "sphereflake"), str(depth), "-o", str(out)], check=True)
    return out


def test_render_estimate_names_the_parts_and_the_option(run, tmp_path):
    scene = flake(tmp_path, 4)
    r = run("render", scene, "-o", tmp_path / "out.exr", "-q", "--accel", "embree-fatray", "--max-memory", "165M")
    assert_clean_failure(r, tmp_path, "embree-fatray accelerator", "512x512 film", "--max-memory",
                         "--accel embree-box needs less")


def test_render_stays_within_the_limit_it_is_given(run, tmp_path):
    scene = flake(tmp_path, 5)  # 66,431 primitives
    stats = tmp_path / "s.json"
    r = run("render", scene, "-o", tmp_path / "out.exr", "-q", "--max-memory", "300M", "--stats", stats)
    assert r.code == 0, r
    if os.environ.get("CONETRACE_SANITIZED"):
        return  # AddressSanitizer's shadow memory and quarantine lie outside any estimate (300.1 MiB here)
    assert json.loads(stats.read_text())["memory"]["peak_rss_mib"] <= 300


def test_film_beyond_the_limit(run, tmp_path):
    r, _ = render_file(run, tmp_path, "ok.nff", GOOD_NFF_HEADER + "s 0 0 0 1\n", "--res", "8192x8192",
                       "--max-memory", "1G")
    assert_clean_failure(r, tmp_path, "8192x8192 film", "--max-memory")


def test_rays_beyond_the_limit(run, tmp_path):
    scene = GOOD_NFF_HEADER + "s 0 0 0 1\n"
    r, _ = render_file(run, tmp_path, "ok.nff", scene, "--mode", "ray", "--spp", "65536", "--res", "1024x1024")
    assert_clean_failure(r, tmp_path, "68719476736 primary rays", "--max-rays")
    r, _ = render_file(run, tmp_path, "ok.nff", scene, "--mode", "ray", "--spp", "4", "--max-rays", "1000")
    assert_clean_failure(r, tmp_path, "1024 primary rays", "--max-rays")
    r, _ = render_file(run, tmp_path, "ok.nff", scene, "--mode", "ray", "--spp", "4", "--max-rays", "1024")
    assert r.code == 0, r


def test_shadow_rays_count_against_the_limit(run, tmp_path):
    # 16 x 16 pixels x 4 rays, each with 8 shadow rays toward the one spherical light.
    scene = json.dumps({"conetrace_scene": 1, "camera": {"from": [0, -5, 1], "at": [0, 0, 0], "resolution": [16, 16]},
                        "lights": [{"type": "sphere", "position": [0, -5, 5], "radius": 1, "radiance": 1}],
                        "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 1}]})
    args = ["--mode", "ray", "--spp", "4", "--shadow-rays", "8"]
    r, _ = render_file(run, tmp_path, "ok.json", scene, *args, "--max-rays", "9215")
    assert_clean_failure(r, tmp_path, "9216 rays (1024 primary rays, each with 8 shadow rays", "--max-rays")
    r, _ = render_file(run, tmp_path, "ok.json", scene, *args, "--max-rays", "9216")
    assert r.code == 0, r


def test_ambient_rays_count_against_the_limit(run, tmp_path):
    # 16 x 16 pixels x 4 rays, each with 8 ambient rays under a grey sky (a point light: one
    # shadow ray, not counted).
    scene = json.dumps({"conetrace_scene": 1, "camera": {"from": [0, -5, 1], "at": [0, 0, 0], "resolution": [16, 16]},
                        "ambient": {"color": [0.2, 0.2, 0.2]},
                        "lights": [{"type": "point", "position": [0, -5, 5]}],
                        "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 1}]})
    args = ["--mode", "ray", "--spp", "4", "--ambient", "cones", "--ambient-rays", "8"]
    r, _ = render_file(run, tmp_path, "ok.json", scene, *args, "--max-rays", "9215")
    assert_clean_failure(r, tmp_path, "9216 rays (1024 primary rays, each with 8 ambient rays)", "--max-rays")
    r, _ = render_file(run, tmp_path, "ok.json", scene, *args, "--max-rays", "9216")
    assert r.code == 0, r
