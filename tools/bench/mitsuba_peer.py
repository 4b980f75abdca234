#!/usr/bin/env python3
"""Mitsuba 3 as the peer renderer (issue 18): translates a conetrace scene, loaded and
resolved through the conetrace package (conetrace.load(...).to_dict()), into a Mitsuba 3
scene (mi.load_dict), renders it, and checks the translation against conetrace's ray mode.
The one file that imports mitsuba and drjit.

    .venv/bin/python tools/bench/mitsuba_peer.py render SCENE [-D name=value] [--res 128x128] [--spp 64]
                                                 [--integrator direct|path] [--bounces N] [-o OUT.exr]
    .venv/bin/python tools/bench/mitsuba_peer.py verify [--scenes six_spheres,figure2] [--res 128]
                                                 [--spp 1024] [--ray-spp 256] [--json FILE]

Install: `.venv/bin/pip install mitsuba` (PyPI; ./tools/test makes .venv). Its variant
llvm_ad_rgb needs LLVM's shared library (Debian 12: `apt-get install libllvm19`); without
it the script falls back to scalar_rgb (much slower) and says so.

How our model maps (conetrace shades a surface with kd x albedo x (N.L) x the light, so its
diffuse BRDF is kd x albedo; Mitsuba's diffuse is reflectance / pi and takes no reflectance
above 1, so the lights carry the factor pi instead):
- camera: perspective, fov across x from our pixel width (core/camera.cpp: the angle spans
  the larger image dimension, its edges or, NFF's pixel_centers, the outer pixel centres),
  box filter, stratified sampler; Mitsuba's film is linear RGB, as our EXR;
- diffuse: `diffuse` of reflectance kd x albedo (clamped to 1), or a `checkerboard`
  texture whose to_uv and per-vertex uv (p.u, p.v on our board axes, scenes/FORMAT.md
  "Textures") put our squares in place;
- our Phong highlight ks (R.V)^shine: `roughconductor` (Beckmann, alpha = sqrt(2 / (shine
  + 2)), the usual Phong-to-Beckmann match) of specular reflectance ks x 2 pi / (shine + 2)
  (the lobe's integral at normal incidence): an approximation;
- reflect: a mirror `conductor` (material none) of reflectance `reflect` (reflect_spread:
  `roughconductor` of alpha tan(spread / 2), approximate); transmittance T: `dielectric` of
  int_ior = ior with reflectance and transmittance T; ours adds these to the diffuse part
  rather than sharing one unit of energy, so they are summed with nested `blendbsdf`s whose
  weights and scaled components add exactly where their sum stays within 1 (bsdf_sum);
  opaque materials are `twosided`;
- lights, each times pi: point lights: `point` of intensity our colour where it falls off
  (a light given by its power); NFF's and our intensity-given lights do not fall off, which
  no Mitsuba emitter does: their intensity is our colour x d^2, d the light's distance to
  the centre of the scene's bounds, exact there and off by (d / d_ref)^2 elsewhere (verify
  makes them falloff lights on both sides); directional: `directional` of irradiance our
  colour; spherical: a `sphere` with an `area` emitter of our radiance (so that the camera
  sees it pi times too bright, and sees it where ours is not `visible`);
- emission (ours lights nothing) and a background that is not black: `area` and
  `constant` emitters of their radiance, seen as ours but lighting the scene too (ours
  does not, but for the background through --ambient): approximations;
- spheres: `sphere` shapes (--spheres mesh: one triangle mesh of all of them instead:
  Mitsuba's per-shape cost is high for thousands); polygons, meshes, cylinders and cones
  (their facets as ours): triangle meshes, one per material (fans: our polygons are convex
  or split by the loader); planes: a square of 400 times the scene's size around the eye's
  foot on the plane;
- the integrator: `direct` (emitter samples only) where no material reflects or transmits,
  else `path` of max_depth = --bounces + 2 (which adds diffuse interreflection ours lacks).
  Each light renders alone and the images are summed (Light passes, below), so that
  Mitsuba's direct integrator pays no light-selection noise.
"""
import argparse
import json
import math
import os
import sys
import time
from pathlib import Path

import numpy as np

INSTALL = ("mitsuba is not installed: `.venv/bin/pip install mitsuba` (and for its llvm_ad_rgb variant "
           "`apt-get install libllvm19` on Debian 12)")

mi = None
dr = None


def import_mitsuba(variant="llvm_ad_rgb", quiet=False):
    """Imports mitsuba with `variant`, falling back to scalar_rgb (with a message) where the
    LLVM backend is missing. Exits with INSTALL where mitsuba is not installed."""
    global mi, dr
    try:
        import drjit
        import mitsuba
    except ImportError:
        sys.exit(INSTALL)
    mi, dr = mitsuba, drjit
    if variant.startswith("llvm") and not dr.has_backend(dr.JitBackend.LLVM):
        print(f"mitsuba: no LLVM backend for {variant} (Debian 12: apt-get install libllvm19); "
              "falling back to scalar_rgb", file=sys.stderr)
        variant = "scalar_rgb"
    mi.set_variant(variant)
    if not quiet:
        print(f"mitsuba {mi.__version__}, variant {variant}", file=sys.stderr)
    return variant


def mitsuba_available():
    try:
        import mitsuba  # noqa: F401
        return True
    except ImportError:
        return False


# ---------------------------------------------------------------------------------------
# Geometry helpers (plain NumPy, no Mitsuba)

def facet_radius(r, segments):
    """core/scene_io/tessellate.cpp: facets at r pi / (N sin(pi / N)), of mean width 2r."""
    return r * math.pi / (segments * math.sin(math.pi / segments))


def frame_from_w(w):
    """Any right-handed frame (u, v, w) around the unit w (the facets' phase does not
    matter to the translation: Mitsuba sees the same prism turned about its axis at most)."""
    a = np.array([1.0, 0, 0]) if abs(w[0]) < 0.9 else np.array([0, 1.0, 0])
    u = np.cross(a, w)
    u /= np.linalg.norm(u)
    return u, np.cross(w, u), w


def cone_facets(shape, default_segments=16):
    """A cylinder or cone shape of the dict as our facets: a list of vertex arrays."""
    base, apex = np.array(shape["base"], float), np.array(shape["apex"], float)
    r0 = shape.get("radius", shape.get("base_radius"))
    r1 = shape.get("radius", shape.get("apex_radius"))
    n = int(shape.get("segments", default_segments))
    axis = apex - base
    u, v, _ = frame_from_w(axis / np.linalg.norm(axis))
    rho0, rho1 = facet_radius(r0, n), facet_radius(r1, n)
    ring = lambda c, rho, i: c + rho * (math.cos(2 * math.pi * (i % n) / n) * u + math.sin(2 * math.pi * (i % n) / n) * v)
    facets = []
    for i in range(n):
        quad = [base] if rho0 == 0 else [ring(base, rho0, i), ring(base, rho0, i + 1)]
        quad += [apex] if rho1 == 0 else [ring(apex, rho1, i + 1), ring(apex, rho1, i)]
        facets.append(np.array(quad[::-1] if shape.get("inside_visible") else quad))
    return facets


def board_axes(n):
    """Our checkerboard's axes u, v for the unit normal n (scenes/FORMAT.md, "Textures")."""
    k = int(np.argmax(np.abs(n)))  # the first of equal maxima, as x before y before z
    i, j = [a for a in range(3) if a != k]
    e = np.eye(3)
    u = e[i] - np.dot(e[i], n) * n
    u /= np.linalg.norm(u)
    v = e[j] - np.dot(e[j], n) * n
    v -= np.dot(v, u) * u
    return u, v / np.linalg.norm(v)


def newell_normal(p):
    n = np.zeros(3)
    for a, b in zip(p, np.roll(p, -1, axis=0)):
        n += [(a[1] - b[1]) * (a[2] + b[2]), (a[2] - b[2]) * (a[0] + b[0]), (a[0] - b[0]) * (a[1] + b[1])]
    return n / np.linalg.norm(n)


def scene_bounds(d):
    """The finite primitives' bounds (centre, half diagonal); the camera's at if none."""
    pts = []
    for s in d["shapes"]:
        t = s["type"]
        if t == "sphere":
            c, r = np.array(s["center"]), s["radius"]
            pts += [c - r, c + r]
        elif t == "polygon":
            pts += list(np.array(s["vertices"]))
        elif t in ("cylinder", "cone"):
            for f in cone_facets(s):
                pts += list(f)
    if not pts:
        at = np.array(d["camera"]["at"], float)
        return at, 1.0
    pts = np.array(pts)
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    return 0.5 * (lo + hi), max(0.5 * np.linalg.norm(hi - lo), 1e-6)


def fov_x_deg(camera, width, height):
    """Mitsuba's horizontal fov for our camera (core/camera.cpp): our pixel width at unit
    distance is 2 tan(fov / 2) over the larger dimension (less one with pixel_centers)."""
    n = max(width, height)
    centres = camera.get("fov_convention") == "pixel_centers" and n > 1
    pixel = 2 * math.tan(math.radians(camera.get("fov_deg", 45)) / 2) / (n - 1 if centres else n)
    return math.degrees(2 * math.atan(pixel * width / 2))


# ---------------------------------------------------------------------------------------
# Materials

def bsdf_sum(parts, scale=1.0):
    """Mitsuba's BSDF for the sum of `parts`, (magnitude, function of a scale giving a BSDF
    dict) pairs: blendbsdf(w) is (1 - w) A + w B, so with w the rest's share of the total
    magnitude M, A the first part scaled by M / its magnitude and B the rest's sum scaled by
    M / theirs, it is exactly the sum, and no reflectance passes M (exact where M <= 1, as
    Mitsuba clamps reflectances to 1)."""
    if len(parts) == 1:
        return parts[0][1](scale)
    total, rest = sum(m for m, _ in parts), sum(m for m, _ in parts[1:])
    return {"type": "blendbsdf", "weight": rest / total, "a": parts[0][1](scale * total / parts[0][0]),
            "b": bsdf_sum(parts[1:], scale * total / rest)}


def rgb(c, k=1.0):
    return {"type": "rgb", "value": [float(x) * k for x in c]}


def reflectance(c, k=1.0):
    """An RGB reflectance, clamped to [0, 1] (Mitsuba refuses more)."""
    return {"type": "rgb", "value": [min(float(x) * k, 1.0) for x in c]}


def material_bsdf(m):
    """Our material (the dict's) as a Mitsuba BSDF dict (the mapping: this file's doc)."""
    parts = []
    kd, color = m.get("kd", 1.0), m.get("color", [1, 1, 1])
    tex = m.get("texture")
    if tex:
        size = tex["size"]
        # Mitsuba's checkerboard takes color0 where frac(u) and frac(v) lie on the same side
        # of 1/2, ours colors[0] where the square indices sum to an even number: with uv =
        # (p.u, p.v) / (2 size) the two agree.
        def diffuse(k, c0=tex["colors"][0], c1=tex["colors"][1]):
            return {"type": "diffuse", "reflectance": {
                "type": "checkerboard", "color0": reflectance(c0, k * kd), "color1": reflectance(c1, k * kd),
                "to_uv": mi.ScalarTransform4f().scale([0.5 / size, 0.5 / size, 1])}}
        parts.append((kd * max(max(tex["colors"][0]), max(tex["colors"][1])), diffuse))
    elif kd > 0 and max(color) > 0:
        parts.append((kd * max(color), lambda k: {"type": "diffuse", "reflectance": reflectance(color, k * kd)}))
    ks, shine = m.get("ks", 0.0), m.get("shine", 1.0)
    if ks > 0:
        alpha = math.sqrt(2 / (shine + 2))
        lobe = ks * 2 * math.pi / (shine + 2)
        parts.append((lobe, lambda k: {"type": "roughconductor", "material": "none", "distribution": "beckmann",
                                       "alpha": alpha, "specular_reflectance": rgb([1, 1, 1], k * lobe)}))
    reflect, spread = m.get("reflect", 0.0), m.get("reflect_spread", 0.0)
    if reflect > 0:
        if spread > 0:
            parts.append((reflect, lambda k: {"type": "roughconductor", "material": "none", "distribution": "beckmann",
                                              "alpha": math.tan(spread / 2),
                                              "specular_reflectance": rgb([1, 1, 1], k * reflect)}))
        else:
            parts.append((reflect, lambda k: {"type": "conductor", "material": "none",
                                              "specular_reflectance": rgb([1, 1, 1], k * reflect)}))
    t = m.get("transmittance", 0.0)
    if t > 0:
        parts.append((t, lambda k: {"type": "dielectric", "int_ior": m.get("ior", 1.0), "ext_ior": 1.0,
                                    "specular_reflectance": reflectance([1, 1, 1], k * t),
                                    "specular_transmittance": reflectance([1, 1, 1], k * t)}))
    parts = [p for p in parts if p[0] > 0]
    if not parts:
        parts.append((1.0, lambda k: {"type": "diffuse", "reflectance": rgb([0, 0, 0])}))
    bsdf = bsdf_sum(parts)
    return bsdf if t > 0 else {"type": "twosided", "bsdf": bsdf}


def reflects_or_transmits(d):
    return any(m.get("reflect", 0) > 0 or m.get("transmittance", 0) > 0 for m in d.get("materials", {}).values())


def emission_of(d, name):
    e = d.get("materials", {}).get(name, {}).get("emission", [0, 0, 0])
    return e if max(e) > 0 else None


# ---------------------------------------------------------------------------------------
# Shapes

def triangle_mesh(name, polys, normals, uvs, bsdf, emitter=None):
    """One mi.Mesh of fans over `polys` (vertex arrays), with per-vertex normals and uvs
    where given (lists parallel to polys, entries None where absent for all)."""
    verts = np.concatenate(polys).astype(np.float32)
    faces, first = [], 0
    for p in polys:
        faces += [[first, first + i, first + i + 1] for i in range(1, len(p) - 1)]
        first += len(p)
    faces = np.array(faces, dtype=np.uint32)
    has_n, has_uv = normals is not None, uvs is not None
    props = mi.Properties()
    props["bsdf"] = mi.load_dict(bsdf)
    if emitter:
        props["emitter"] = mi.load_dict(emitter)
    if not has_n:
        props["face_normals"] = True
    mesh = mi.Mesh(name, len(verts), len(faces), props=props, has_vertex_normals=has_n, has_vertex_texcoords=has_uv)
    params = mi.traverse(mesh)
    params["vertex_positions"] = verts.ravel()
    params["faces"] = faces.ravel()
    if has_n:
        params["vertex_normals"] = np.concatenate(normals).astype(np.float32).ravel()
    if has_uv:
        params["vertex_texcoords"] = np.concatenate(uvs).astype(np.float32).ravel()
    params.update()
    return mesh


def sphere_mesh_vertices(center, radius, rings=12, sectors=24):
    """A UV sphere (for --spheres mesh): its triangles as 3-vertex polygons, normals radial."""
    tris, normals = [], []
    for i in range(rings):
        t0, t1 = math.pi * i / rings, math.pi * (i + 1) / rings
        for j in range(sectors):
            p0, p1 = 2 * math.pi * j / sectors, 2 * math.pi * (j + 1) / sectors
            dirs = [np.array([math.sin(t) * math.cos(p), math.sin(t) * math.sin(p), math.cos(t)])
                    for t, p in ((t0, p0), (t1, p0), (t1, p1), (t0, p1))]
            for tri in ((0, 1, 2), (0, 2, 3)):
                ns = np.array([dirs[k] for k in tri])
                if np.linalg.norm(np.cross(ns[1] - ns[0], ns[2] - ns[0])) < 1e-12:
                    continue  # the degenerate triangle at a pole
                tris.append(center + radius * ns)
                normals.append(ns)
    return tris, normals


class Translation:
    """A conetrace scene dict made into Mitsuba scenes, one per light pass (see passes)."""

    def __init__(self, d, width=None, height=None, integrator=None, bounces=0, spheres="shapes",
                 sampler="stratified"):
        self.d, self.sampler = d, sampler
        cam = d["camera"]
        self.width, self.height = width or cam["resolution"][0], height or cam["resolution"][1]
        self.integrator = integrator or ("path" if reflects_or_transmits(d) else "direct")
        self.bounces = bounces
        self.center, self.radius = scene_bounds(d)
        self.bsdfs = {name: material_bsdf(m) for name, m in d.get("materials", {}).items()}
        self.bsdfs.setdefault(None, material_bsdf({}))
        # The shapes as Mitsuba objects, twice where a material emits: without emission for
        # the lights' passes, with it for the pass of the emission (and the background).
        self.emissive = any(emission_of(d, s.get("material")) for s in d["shapes"])
        self.geometry = self._geometry(spheres, emission=False)
        self.emissive_geometry = self._geometry(spheres, emission=True) if self.emissive else None

    def _bsdf(self, name):
        return self.bsdfs[name] if name in self.bsdfs else self.bsdfs[None]

    def _geometry(self, spheres, emission):
        """The shapes' Mitsuba objects (by key), with the emission of emissive materials if
        `emission`."""
        d, out = self.d, {}
        emission_of_ = (lambda d, name: emission_of(d, name)) if emission else (lambda d, name: None)
        sphere_groups = {}
        for i, s in enumerate(x for x in d["shapes"] if x["type"] == "sphere"):
            mat = s.get("material")
            em = emission_of_(d, mat)
            if spheres == "mesh" and not s.get("inside_visible"):
                sphere_groups.setdefault(mat, []).append(s)
                continue
            shape = {"type": "sphere", "center": s["center"], "radius": s["radius"], "bsdf": self._bsdf(mat)}
            if s.get("inside_visible"):
                shape["flip_normals"] = True
            if em:
                shape["emitter"] = {"type": "area", "radiance": rgb(em)}
            out[f"sphere_{i}"] = shape
        for k, (mat, group) in enumerate(sphere_groups.items()):
            tris, normals = [], []
            for s in group:
                t, n = sphere_mesh_vertices(np.array(s["center"], float), s["radius"])
                tris += t
                normals += n
            em = emission_of_(d, mat)
            out[f"sphere_mesh_{k}"] = triangle_mesh(f"sphere_mesh_{k}", tris, normals, None, self._bsdf(mat),
                                                    {"type": "area", "radiance": rgb(em)} if em else None)
        # Polygons (cylinders and cones as their facets), by material and by whether they
        # carry normals; uvs where the material has a checker.
        groups = {}
        for s in d["shapes"]:
            if s["type"] == "polygon":
                polys = [(np.array(s["vertices"], float), np.array(s["normals"], float) if "normals" in s else None)]
            elif s["type"] in ("cylinder", "cone"):
                polys = [(f, None) for f in cone_facets(s)]
            elif s["type"] == "plane":
                polys = [(self._plane_square(s), None)]
            else:
                continue
            for p, n in polys:
                groups.setdefault((s.get("material"), n is not None), []).append((p, n))
        for k, ((mat, with_normals), items) in enumerate(groups.items()):
            checker = "texture" in d.get("materials", {}).get(mat, {})
            uvs = None
            if checker:
                uvs = []
                for p, _ in items:
                    u, v = board_axes(newell_normal(p))
                    uvs.append(np.stack([p @ u, p @ v], axis=1))
            em = emission_of_(d, mat)
            out[f"mesh_{k}"] = triangle_mesh(f"mesh_{k}", [p for p, _ in items],
                                             [n for _, n in items] if with_normals else None, uvs, self._bsdf(mat),
                                             {"type": "area", "radiance": rgb(em)} if em else None)
        return out

    def _plane_square(self, s):
        """A square in the plane, 400 times the scene's size, around the eye's foot on it."""
        n = np.array(s["normal"], float)
        n /= np.linalg.norm(n)
        p0, eye = np.array(s["point"], float), np.array(self.d["camera"]["from"], float)
        foot = eye - np.dot(eye - p0, n) * n
        half = 200 * max(self.radius, np.linalg.norm(eye - self.center), 1e-3)
        u, v = board_axes(n)
        return np.array([foot + half * (a * u + b * v) for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1))])

    def _sensor(self, spp):
        cam = self.d["camera"]
        return {"type": "perspective", "fov": fov_x_deg(cam, self.width, self.height), "fov_axis": "x",
                "near_clip": max(cam.get("hither", 0), 1e-4 * self.radius),
                "far_clip": 1e4 * max(self.radius, np.linalg.norm(np.array(cam["from"]) - self.center)),
                "to_world": mi.ScalarTransform4f().look_at(origin=cam["from"], target=cam["at"], up=cam.get("up", [0, 0, 1])),
                "sampler": {"type": self.sampler, "sample_count": spp},
                "film": {"type": "hdrfilm", "width": self.width, "height": self.height, "pixel_format": "rgb",
                         "rfilter": {"type": "box"}}}

    def _light(self, light, falloff_everywhere):
        c = light.get("color", [1, 1, 1])
        if light["type"] == "point":
            if "power" in light or falloff_everywhere:
                return {"type": "point", "position": light["position"], "intensity": rgb(c, math.pi)}
            d2 = float(np.sum((np.array(light["position"]) - self.center) ** 2))
            return {"type": "point", "position": light["position"], "intensity": rgb(c, math.pi * max(d2, 1e-12))}
        if light["type"] == "directional":
            return {"type": "directional", "direction": light["direction"], "irradiance": rgb(c, math.pi)}
        return {"type": "sphere", "center": light["position"], "radius": light["radius"],
                "bsdf": {"type": "diffuse", "reflectance": rgb([0, 0, 0])},
                "emitter": {"type": "area", "radiance": rgb(c, math.pi)}}

    def passes(self, falloff_everywhere=False):
        """The emitters of each pass, and whether it is that of the emissive shapes: every
        light alone, then (if any) the emission and the background. A spherical light's
        sphere stays in the other passes, black, as our emitter sphere shadows the other
        lights."""
        out = []
        lights = self.d.get("lights", [])
        for i, light in enumerate(lights):
            scene = {f"light_{i}": self._light(light, falloff_everywhere)}
            for j, other in enumerate(lights):
                if j != i and other["type"] == "sphere":
                    scene[f"light_{j}"] = {"type": "sphere", "center": other["position"], "radius": other["radius"],
                                           "bsdf": {"type": "diffuse", "reflectance": rgb([0, 0, 0])}}
            out.append((scene, False))
        bg = self.d.get("background", [0, 0, 0])
        if max(bg) > 0 or self.emissive:
            out.append(({"background": {"type": "constant", "radiance": rgb(bg)}} if max(bg) > 0 else {}, True))
        return out

    def scenes(self, spp, falloff_everywhere=False):
        """One loaded mi.Scene per pass, at `spp` samples per pixel."""
        if self.integrator == "direct":
            integrator = {"type": "direct", "emitter_samples": 1, "bsdf_samples": 0}
        else:
            integrator = {"type": "path", "max_depth": self.bounces + 2}
        loaded = []
        for emitters, emissive in self.passes(falloff_everywhere):
            geometry = self.emissive_geometry if emissive and self.emissive else self.geometry
            scene = {"type": "scene", "integrator": integrator, "sensor": self._sensor(spp), **geometry, **emitters}
            loaded.append(mi.load_dict(scene))
        return loaded


def render_passes(scenes, spp, seed=0):
    """The sum of the passes' images, (height, width, 3) float64, and the render seconds
    (mi.render until the image is in memory, summed over the passes)."""
    total, seconds = None, 0.0
    for i, scene in enumerate(scenes):
        t0 = time.perf_counter()
        image = np.array(mi.render(scene, spp=spp, seed=seed * 1000 + i), dtype=np.float64)
        seconds += time.perf_counter() - t0
        total = image[:, :, :3] if total is None else total + image[:, :, :3]
    return total, seconds


# ---------------------------------------------------------------------------------------
# Scene preparation shared with the equal-error benchmark

def diffuse(d, keep_mirrors=False):
    """The dict made diffuse as tools/bench/shadows.py makes the teapot: no highlight, no
    mirror or glass, black background and no sky, every light casting shadows (so that both
    renderers compute the same light paths: direct light on Lambertian surfaces). With
    keep_mirrors, mirrors (reflect, reflect_spread) stay: the light paths are then the same
    up to a path depth (Translation's bounces)."""
    d = json.loads(json.dumps(d))
    for m in d.get("materials", {}).values():
        m.update(ks=0.0, transmittance=0.0, transmit_spread=0.0)
        if not keep_mirrors:
            m.update(reflect=0.0, reflect_spread=0.0)
    d["background"] = [0.0, 0.0, 0.0]
    d.pop("ambient", None)
    # Mitsuba's lights all cast shadows: so do ours here (six_spheres' do not).
    for light in d.get("lights", []):
        light["shadows"] = True
    return d


def with_falloff(d, center):
    """The dict with every point light that does not fall off made one that does, as
    bright as before at `center` (what Mitsuba's point light can render exactly)."""
    d = json.loads(json.dumps(d))
    for light in d.get("lights", []):
        if light["type"] == "point" and "power" not in light:
            d2 = float(np.sum((np.array(light["position"]) - center) ** 2))
            light["color"] = [c * light.get("intensity", 1.0) * d2 for c in light.get("color", [1, 1, 1])]
            light.pop("intensity", None)
            light["power"] = 4 * math.pi
    return d


def rel_rmse(image, ref):
    """RMSE over R, G, B (the root of the channels' mean squared errors' mean) over the
    reference's mean R, G, B: tools/bench/shadows.py's measure."""
    return float(np.sqrt(np.mean((image - ref) ** 2)) / np.mean(ref))


# ---------------------------------------------------------------------------------------
# Commands

def scene_dict(path, defines, res):
    import conetrace
    defs = {}
    for text in defines or []:
        k, _, v = text.partition("=")
        defs[k] = v
    scene = conetrace.load(path, defs)
    if res:
        w, h = (int(x) for x in res.split("x"))
        scene.set_camera(resolution=[w, h])
    return scene.to_dict()


def write_exr(path, rgb_image):
    bitmap = mi.Bitmap(rgb_image.astype(np.float32), mi.Bitmap.PixelFormat.RGB)
    bitmap.write(str(path))


def cmd_render(a):
    import_mitsuba(a.variant)
    d = scene_dict(a.scene, a.define, a.res)
    if a.diffuse:
        d = diffuse(d)
    t = Translation(d, integrator=a.integrator, bounces=a.bounces, spheres=a.spheres)
    t0 = time.perf_counter()
    scenes = t.scenes(a.spp)
    load_s = time.perf_counter() - t0
    image, seconds = render_passes(scenes, a.spp)
    write_exr(a.output, image)
    print(f"{a.output}: {t.width}x{t.height}, {len(scenes)} pass(es), {t.integrator}, {a.spp} spp: "
          f"load {load_s:.2f} s, render {seconds:.2f} s (first render: includes the JIT's compile)")


def cmd_verify(a):
    """Both renderers on the same diffuse scene, with point lights that fall off (the one
    light model both have), at high samples: their mean absolute difference."""
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from benchlib import SHARED, ROOT, Table, add_json_option, emit, machine  # noqa: F401
    import conetrace
    import_mitsuba(a.variant)
    rows = Table("mitsuba_verify", f"The translation checked: each scene made diffuse, its point lights falling off, "
                 f"at {a.res}x{a.res}; conetrace ray mode at {a.ray_spp} spp x {a.shadow_rays} shadow rays "
                 f"(--footprint {a.footprint}) against Mitsuba at {a.spp} spp",
                 [("scene", ""), ("ours mean", "{:.4f}"), ("Mitsuba mean", "{:.4f}"), ("mean abs diff", "{:.5f}"),
                  ("over our mean", "{:.4f}"), ("Mitsuba rel RMSE vs ours", "{:.4f}")])
    for name in a.scenes:
        path = scene_path(name)
        d = diffuse(conetrace.load(path).to_dict())
        d["camera"]["resolution"] = [a.res, a.res]
        center, _ = scene_bounds(d)
        d = with_falloff(d, center)
        ours = conetrace.load(d).render(mode="ray", spp=a.ray_spp, shadow_rays=a.shadow_rays,
                                        footprint=a.footprint).rgba[:, :, :3]
        ours = np.array(ours, dtype=np.float64)
        t = Translation(d, spheres=a.spheres)
        theirs, _ = render_passes(t.scenes(a.spp), a.spp)
        if a.save:
            Path(a.save).mkdir(parents=True, exist_ok=True)
            write_exr(Path(a.save) / f"{name}_mitsuba.exr", theirs)
            write_exr(Path(a.save) / f"{name}_conetrace.exr", ours)
        diff = float(np.mean(np.abs(theirs - ours)))
        rows.add(name, float(np.mean(ours)), float(np.mean(theirs)), diff, diff / float(np.mean(ours)),
                 rel_rmse(theirs, ours))
    emit(a, [rows], settings={"res": a.res, "spp": a.spp, "ray_spp": a.ray_spp, "shadow_rays": a.shadow_rays,
                              "footprint": a.footprint})


def scene_path(name):
    """A scene by its short name: scenes/NAME.json, else ../shared/spd/NAME.nff, else a path."""
    root = Path(__file__).resolve().parents[2]
    for p in (root / "scenes" / f"{name}.json", root.parent / "shared" / "spd" / f"{name}.nff"):
        if p.is_file():
            return p
    if Path(name).is_file():
        return Path(name)
    sys.exit(f"mitsuba_peer.py: no scene {name!r} (scenes/NAME.json, ../shared/spd/NAME.nff or a path)")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--variant", default="llvm_ad_rgb", help="Mitsuba variant (default llvm_ad_rgb)")
    p.add_argument("--spheres", choices=["shapes", "mesh"], default="shapes",
                   help="spheres as Mitsuba sphere shapes (exact) or one triangle mesh per material")
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("render", help="render a scene with Mitsuba")
    r.add_argument("scene")
    r.add_argument("-D", dest="define", action="append", metavar="NAME=VALUE", help="as conetrace's -D")
    r.add_argument("--res", help="WxH (default: the scene's)")
    r.add_argument("--spp", type=int, default=64)
    r.add_argument("--integrator", choices=["direct", "path"])
    r.add_argument("--bounces", type=int, default=0, help="as conetrace's --bounces (path: max_depth = N + 2)")
    r.add_argument("--diffuse", action="store_true", help="make the scene diffuse first (as the benchmarks do)")
    r.add_argument("-o", "--output", default="mitsuba.exr")
    v = sub.add_parser("verify", help="compare the translation with conetrace's ray mode")
    v.add_argument("--scenes", type=lambda s: s.split(","), default=["six_spheres", "figure2"])
    v.add_argument("--res", type=int, default=128)
    v.add_argument("--spp", type=int, default=1024, help="Mitsuba's samples per pixel")
    v.add_argument("--ray-spp", type=int, default=256, help="conetrace ray mode's samples per pixel")
    v.add_argument("--shadow-rays", type=int, default=16, help="conetrace ray mode's shadow rays per spherical light")
    v.add_argument("--footprint", default="equal-area",
                   help="conetrace's --footprint: its rays cover a disk (equal-area: of the pixel's area), Mitsuba's box "
                        "filter the pixel's square")
    v.add_argument("--save", metavar="DIR", help="write both images as EXR into DIR")
    v.add_argument("--json", type=Path, metavar="FILE", help="also write the table as JSON")
    a = p.parse_args()
    if not mitsuba_available():
        # Run with another Python (python3): the project's .venv/ may have it.
        venv_python = Path(__file__).resolve().parents[2] / ".venv" / "bin" / "python"
        if venv_python.is_file() and Path(sys.prefix).resolve() != venv_python.parents[1].resolve():
            os.execv(str(venv_python), [str(venv_python), *sys.argv])
        sys.exit(INSTALL)
    {"render": cmd_render, "verify": cmd_verify}[a.command](a)


if __name__ == "__main__":
    main()
