// NFF loader: every SPD database loads with its known counts and view, and every error
// rule gives file:line(:col) and says what was expected.
#include <chrono>
#include <cmath>

#include "core/scene.h"
#include "tests/unit/core/scene_io/test_scene_io_helpers.h"

namespace ct {
namespace {

using test::load_error;
using test::write_file;

std::string spd(const char* name) { return std::string(CT_SHARED_DIR) + "/spd/" + name; }

struct SpdCounts {
  const char* file;
  size_t spheres, polygons, patches, cylinders, lights;
};

size_t count_patches(const Scene& s) {
  size_t n = 0;
  for (const Polygon& p : s.polygons) n += p.has_vertex_normals;
  return n;
}

TEST(NffSpd, EveryDatabaseLoadsWithItsCounts) {
  // polygons = "p" + "pp" entities (cylinders are counted apart).
  const SpdCounts expected[] = {
      {"balls.nff", 7381, 1, 0, 0, 3},    {"balls-1.nff", 10, 1, 0, 0, 3},     {"balls-2.nff", 91, 1, 0, 0, 3},
      {"balls-5.nff", 66430, 1, 0, 0, 3}, {"gears.nff", 0, 9345, 0, 0, 5},     {"mount.nff", 4, 8192, 0, 0, 1},
      {"rings.nff", 4200, 1, 0, 4200, 3}, {"teapot.nff", 0, 2292, 2256, 0, 2}, {"tetra.nff", 0, 4096, 0, 0, 1},
      {"tree.nff", 4095, 1, 0, 4095, 7},
  };
  for (const SpdCounts& e : expected) {
    SCOPED_TRACE(e.file);
    const SceneLoadOptions o;
    const Scene s = load_scene(spd(e.file), o);
    EXPECT_EQ(s.spheres.size(), e.spheres);
    EXPECT_EQ(s.polygons.size(), e.polygons + e.cylinders * size_t(o.cylinder_segments));
    EXPECT_EQ(count_patches(s), e.patches);
    EXPECT_EQ(size_t(s.tessellated_cylinders()), e.cylinders);
    EXPECT_EQ(s.lights.size(), e.lights);
    EXPECT_EQ(s.sphere_locs.size(), s.spheres.size());
    EXPECT_EQ(s.polygon_locs.size(), s.polygons.size());
    EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
    if (e.patches) {
      EXPECT_EQ(s.normals.size(), s.vertices.size());
    }
    // Light intensity: the SPD convention, 1/sqrt(number of lights) each, white.
    for (const Light& l : s.lights) {
      EXPECT_NEAR(l.color.x, 1 / std::sqrt(double(e.lights)), 1e-12);
      EXPECT_EQ(l.color.x, l.color.z);
    }
  }
}

TEST(NffSpd, ViewOfBalls) {
  const Scene s = load_scene(spd("balls.nff"));
  const CameraSpec& c = s.camera;
  EXPECT_EQ(c.from.x, 2.1);
  EXPECT_EQ(c.from.y, 1.3);
  EXPECT_EQ(c.from.z, 1.7);
  EXPECT_EQ(c.at.x, 0);
  EXPECT_EQ(c.up.z, 1);
  EXPECT_EQ(c.fov_deg, 45);
  EXPECT_EQ(c.hither, 0.01);
  EXPECT_EQ(c.width, 512);
  EXPECT_EQ(c.height, 512);
  EXPECT_EQ(c.fov_convention, FovConvention::pixel_centers);
  EXPECT_EQ(c.loc.line, 2);
  EXPECT_NEAR(s.background.x, 0.078, 1e-15);
  // f 1 0.9 0.7 0.5 0.5 3.0827 0 1 applies to the spheres.
  const Material& m = s.materials[s.spheres[0].material];
  EXPECT_EQ(m.color.y, 0.9);
  EXPECT_EQ(m.kd, 0.5);
  EXPECT_EQ(m.shine, 3.0827);
  EXPECT_EQ(s.sphere_locs[0].line, 19);
  EXPECT_EQ(s.polygon_locs[0].line, 13);
}

TEST(NffSpd, LoadTimes) {
  for (const char* f : {"balls-5.nff", "gears.nff"}) {
    const auto t0 = std::chrono::steady_clock::now();
    load_scene(spd(f));
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("load %s: %.1f ms\n", f, s * 1e3);
#if defined(NDEBUG) && !defined(__SANITIZE_ADDRESS__)
    EXPECT_LT(s, 0.5) << f;
#endif
  }
}

const char* kView = "v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 40\nhither 0.5\nresolution 64 32\n";

TEST(Nff, TokenBasedLayoutAndDefaults) {
  // The view on one line, a light with colour, a sphere before any f (default material),
  // a polygon split over lines, a negative radius, comments anywhere.
  const std::string text =
      "# comment\nv from 0 0 5 at 0 0 0 up 0 1 0 angle 40 hither 0.5 resolution 64 32\n"
      "l 1 2 3 0.5 0.25 1 # coloured\nl 4 5 6\n"
      "s 0 0 0 -2\n"
      "p 3 0 0 0\n1 0 0\n  0 1 0\n"
      "f 1 0 0 1 0 1 0 1\nf 1 0 0 1 0 1 0 1\ns 1 1 1 1#c\n";
  const Scene s = load_scene(write_file("layout.nff", text));
  ASSERT_EQ(s.spheres.size(), 2u);
  EXPECT_TRUE(s.spheres[0].inside_visible);
  EXPECT_EQ(s.spheres[0].radius, 2);
  EXPECT_EQ(s.materials[s.spheres[0].material].name, "default");
  EXPECT_EQ(s.materials[s.spheres[0].material].kd, 1);
  EXPECT_EQ(s.materials.size(), 2u);  // default + one f (the repeated f is shared)
  ASSERT_EQ(s.lights.size(), 2u);
  EXPECT_NEAR(s.lights[0].color.y, 0.25 / std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(s.lights[1].color.x, 1 / std::sqrt(2.0), 1e-15);
  EXPECT_EQ(s.camera.width, 64);
  EXPECT_EQ(s.camera.height, 32);
  EXPECT_EQ(s.camera.hither, 0.5);
  ASSERT_EQ(s.polygons.size(), 1u);
  EXPECT_EQ(s.polygon_locs[0].line, 6);
  EXPECT_EQ(s.sphere_locs[1].line, 11);
}

TEST(Nff, PolygonalPatchNormals) {
  const std::string text = std::string(kView) +
                           "p 3 0 0 0 1 0 0 0 1 0\n"
                           "pp 3\n0 0 0 0 0 2\n1 0 0 0 0 1\n0 1 0 0 0 1\n";
  const Scene s = load_scene(write_file("pp.nff", text));
  ASSERT_EQ(s.polygons.size(), 2u);
  EXPECT_FALSE(s.polygons[0].has_vertex_normals);
  EXPECT_TRUE(s.polygons[1].has_vertex_normals);
  ASSERT_EQ(s.normals.size(), s.vertices.size());
  EXPECT_EQ(s.normals[0].z, 0);  // the plain polygon has none
  EXPECT_EQ(s.normals[3].z, 1);  // normalised
}

TEST(Nff, ConeTessellated) {
  SceneLoadOptions o;
  o.cylinder_segments = 8;
  const std::string text = std::string(kView) + "c 0 0 0 1 0 0 2 0\nc 0 0 0 -1 0 0 1 -1\n";
  const Scene s = load_scene(write_file("cone.nff", text), o);
  EXPECT_EQ(s.tessellated_cylinders(), 2);
  ASSERT_EQ(s.polygons.size(), 16u);
  EXPECT_EQ(s.polygons[0].count, 3u);  // apex radius 0: triangles
  EXPECT_EQ(s.polygons[8].count, 4u);
  EXPECT_EQ(s.polygon_locs[8].line, 9);
  // Inside visible: the facets face the axis.
  const Polygon& p = s.polygons[8];
  const Vec3 c = p.bound_center;
  EXPECT_LT(dot(p.normal, Vec3{c.x, c.y, 0}), 0);
  EXPECT_GT(dot(s.polygons[0].normal, Vec3{s.polygons[0].bound_center.x, s.polygons[0].bound_center.y, 0}), 0);
}

TEST(Nff, DegeneratePolygonDroppedWithWarning) {
  const std::string text = std::string(kView) + "p 3\n0 0 0\n1 1 1\n2 2 2\ns 0 0 0 1\n";
  const Scene s = load_scene(write_file("degenerate.nff", text));
  EXPECT_EQ(s.polygons.size(), 0u);
  ASSERT_EQ(s.warnings.size(), 2u);  // and "no lights"
  EXPECT_CONTAINS(s.warnings[0], "degenerate.nff:8:1: dropped a degenerate polygon (p)");
}

std::string nff_error(const std::string& name, const std::string& body, bool view = true) {
  return load_error(write_file(name, (view ? std::string(kView) : std::string()) + body));
}

TEST(NffErrors, UnknownEntityListsTheValidOnes) {
  const std::string e = nff_error("unknown.nff", "s 0 0 0 1\nsphere 1 2 3 4\n");
  EXPECT_CONTAINS(e, "unknown.nff:9:1");
  EXPECT_CONTAINS(e, "unknown NFF entity 'sphere'");
  EXPECT_CONTAINS(e, "v, b, l, f, c, s, p, pp");
}

TEST(NffErrors, BadNumberNamesTheField) {
  const std::string e = nff_error("badnum.nff", "s 0 0 0 abc\n");
  EXPECT_CONTAINS(e, "badnum.nff:8:9");
  EXPECT_CONTAINS(e, "expected a number for the sphere radius, got 'abc'");
  EXPECT_CONTAINS(e, "s 0 0 0 abc\n");  // the line, for the caret
}

TEST(NffErrors, NanInfAndOverflow) {
  EXPECT_CONTAINS(nff_error("nan.nff", "s 0 nan 0 1\n"), "nan.nff:8:5");
  EXPECT_CONTAINS(nff_error("nan2.nff", "s 0 nan 0 1\n"), "not finite");
  EXPECT_CONTAINS(nff_error("inf.nff", "s 0 0 0 inf\n"), "not finite");
  EXPECT_CONTAINS(nff_error("inf2.nff", "s 0 0 0 -infinity\n"), "not finite");
  const std::string e = nff_error("overflow.nff", "s 0 0 1e999 1\n");
  EXPECT_CONTAINS(e, "overflow.nff:8:7");
  EXPECT_CONTAINS(e, "out of range");
  EXPECT_CONTAINS(nff_error("lnan.nff", "l 0 0 0 nan 1 1\ns 0 0 0 1\n"), "light red");
}

TEST(NffErrors, ZeroRadius) {
  const std::string e = nff_error("zero.nff", "s 0 0 0 0\n");
  EXPECT_CONTAINS(e, "zero.nff:8:9");
  EXPECT_CONTAINS(e, "radius is zero");
}

TEST(NffErrors, ConeProblems) {
  EXPECT_CONTAINS(nff_error("coincident.nff", "c 1 1 1 1 1 1 1 1\n"), "coincide");
  EXPECT_CONTAINS(nff_error("coincident2.nff", "c 1 1 1 1 1 1 1 1\n"), "coincident2.nff:8");
  EXPECT_CONTAINS(nff_error("zeroradii.nff", "c 0 0 0 0 0 0 1 0\n"), "both radii are zero");
  EXPECT_CONTAINS(nff_error("signs.nff", "c 0 0 0 1 0 0 1 -1\n"), "opposite signs");
}

TEST(NffErrors, TruncatedEntitiesNameTheirStart) {
  const std::string e = nff_error("trunc.nff", "p 4\n0 0 0\n1 0 0\n1 1 0\n");
  EXPECT_CONTAINS(e, "trunc.nff:11:6");
  EXPECT_CONTAINS(e, "the file ends inside the polygon (p) started at line 8");
  EXPECT_CONTAINS(e, "vertex 4 of 4");
  const std::string v = load_error(write_file("truncv.nff", "v\nfrom 0 0 5\nat 0 0 0\nup 0 1\n"));
  EXPECT_CONTAINS(v, "the file ends inside the view (v) started at line 1");
  EXPECT_CONTAINS(v, "up z");
  EXPECT_CONTAINS(nff_error("truncs.nff", "s 0 0 0\n"), "expected the sphere radius");
  EXPECT_CONTAINS(nff_error("truncf.nff", "f 1 1 1 1 0\n"), "material (f) started at line 8");
}

TEST(NffErrors, MissingRadiusBeforeTheNextEntity) {
  const std::string e = nff_error("missing.nff", "s 0 0 0\ns 1 1 1 1\ns 2 2 2 bad\n");
  // Both errors are reported: recovery resumes at the next line's entity.
  EXPECT_CONTAINS(e,
                  "missing.nff:9:1: error: sphere (s) started at line 8: expected a number "
                  "for the sphere radius, got 's'");
  EXPECT_CONTAINS(e, "missing.nff:10:9: error: sphere (s): expected a number");
  // A misspelt entity right after a broken one is reported too.
  const std::string m = nff_error("misspelt.nff", "s 0 0 0 x\nsphere 1 2 3 4\n");
  EXPECT_CONTAINS(m, "misspelt.nff:8:9");
  EXPECT_CONTAINS(m, "misspelt.nff:9:1: error: unknown NFF entity 'sphere'");
}

TEST(NffErrors, PolygonCounts) {
  EXPECT_CONTAINS(nff_error("two.nff", "p 2\n0 0 0\n1 0 0\n"), "at least 3 vertices");
  EXPECT_CONTAINS(nff_error("two2.nff", "p 2\n0 0 0\n1 0 0\n"), "two2.nff:8:3");
  const std::string e = nff_error("absurd.nff", "p 2000000000\n0 0 0\n");
  EXPECT_CONTAINS(e, "absurd.nff:8:3");
  EXPECT_CONTAINS(e, "absurd");
  EXPECT_CONTAINS(nff_error("huge.nff", "p 99999999999999999999999\n"), "out of range");
  EXPECT_CONTAINS(nff_error("frac.nff", "p 3.5\n"), "expected an integer for the vertex count");
  EXPECT_CONTAINS(nff_error("zeronormal.nff", "pp 3\n0 0 0 0 0 0\n1 0 0 0 0 1\n0 1 0 0 0 1\n"),
                  "normal of vertex 1 is zero");
}

TEST(NffErrors, ViewRules) {
  auto view = [](const std::string& angle, const std::string& res) {
    return "v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle " + angle + "\nhither 0\nresolution " + res + "\ns 0 0 0 1\n";
  };
  const std::string a = load_error(write_file("angle.nff", view("180", "64 64")));
  EXPECT_CONTAINS(a, "angle.nff:5:7");
  EXPECT_CONTAINS(a, "(0, 180)");
  EXPECT_CONTAINS(load_error(write_file("angle0.nff", view("0", "64 64"))), "(0, 180)");
  const std::string r = load_error(write_file("res.nff", view("45", "64 16385")));
  EXPECT_CONTAINS(r, "res.nff:7:15");
  EXPECT_CONTAINS(r, "1..16384");
  EXPECT_CONTAINS(load_error(write_file("res0.nff", view("45", "0 64"))), "1..16384");
  const std::string k = load_error(write_file("kw.nff",
                                              "v\nfrom 0 0 5\nlookat 0 0 0\n"
                                              "up 0 0 1\ns 0 0 0 1\ns 1 1 1 1\n"));
  EXPECT_CONTAINS(k, "kw.nff:3:1");
  EXPECT_CONTAINS(k, "expected the 'at' keyword");
  EXPECT_EQ(k.find("before the view"), std::string::npos) << k;  // no cascade
  EXPECT_CONTAINS(load_error(write_file("noview.nff", "s 0 0 0 1\n")), "before the view");
  // Without objects, the view is still missing where the file ends.
  EXPECT_CONTAINS(load_error(write_file("noview2.nff", "b 0 0 0\nl 1 1 1\n# end\n")),
                  "noview2.nff:3:6: error: at end of file: no view (v) in the file");
  EXPECT_CONTAINS(nff_error("second.nff", "s 0 0 0 1\nv\n"),
                  "second.nff:9:1: error: a second view (v); the first is at line 1");
  EXPECT_CONTAINS(nff_error("latelight.nff", "s 0 0 0 1\nl 1 1 1\n"),
                  "latelight.nff:9:1: error: the light (l) must come before any object");
  EXPECT_CONTAINS(load_error(write_file("up.nff",
                                        "v from 0 0 5 at 0 0 0 up 0 0 1 angle 45 "
                                        "hither 0 resolution 8 8\n")),
                  "parallel");
}

TEST(NffErrors, EmptyGarbageAndMissingFiles) {
  EXPECT_CONTAINS(load_error(write_file("empty.nff", "")), "empty.nff:1:1: error: the file is empty");
  EXPECT_CONTAINS(load_error(write_file("comments.nff", "# nothing\n")),
                  "comments.nff:1:10: error: at end of file: the file has only comments");
  std::string garbage;
  for (int i = 0; i < 100000; ++i) garbage += static_cast<char>((i * 7919) % 256);
  const std::string g = load_error(write_file("garbage.nff", garbage));
  EXPECT_CONTAINS(g, "garbage.nff:1:1");
  EXPECT_CONTAINS(g, "unknown NFF entity");
  EXPECT_LT(g.size(), 6000u);  // short quotes, capped error count
  const std::string m = load_error("/nonexistent/dir/scene.nff");
  EXPECT_CONTAINS(m, "/nonexistent/dir/scene.nff");
  EXPECT_CONTAINS(m, "No such file or directory");
  EXPECT_CONTAINS(load_error(test::temp_dir() + "/"), "extension");
  std::filesystem::create_directories(test::temp_dir() + "/dir.nff");
  EXPECT_CONTAINS(load_error(test::temp_dir() + "/dir.nff"), "it is a directory, not a regular file");
}

TEST(NffErrors, LongTokensAreQuotedShortly) {
  const std::string e = nff_error("long.nff", "s 0 0 0 " + std::string(100000, 'x') + "\n");
  EXPECT_CONTAINS(e, "... (100000 bytes)");
  EXPECT_LT(e.size(), 1000u);
}

TEST(NffErrors, DefinesAreRejected) {
  SceneLoadOptions o;
  o.defines["radius"] = "2";
  EXPECT_CONTAINS(load_error(spd("balls-1.nff"), o), "NFF scenes have no parameters");
}

TEST(SceneLoad, ExtensionDispatch) {
  const std::string e = load_error(write_file("scene.txt", "s 0 0 0 1\n"));
  EXPECT_CONTAINS(e, "unknown scene file extension '.txt'");
  EXPECT_CONTAINS(e, ".json, .nff, .obj, .ply, .off");
  // Case-insensitive.
  const Scene s = load_scene(write_file("UPPER.NFF", std::string(kView) + "s 0 0 0 1\n"));
  EXPECT_EQ(s.spheres.size(), 1u);
}

}  // namespace
}  // namespace ct
