// The numeric range every loader enforces (core/scene_io/scene_ranges.h): values beyond it are
// errors at file:line:col that say why, in NFF, JSON and mesh files alike; the largest
// values inside it load; out-of-range values are not misreported as geometry problems;
// a bad value from -D says it came from -D.
#include <string>

#include "core/scene.h"
#include "core/scene_io/scene_ranges.h"
#include "tests/unit/core/scene_io/test_scene_io_helpers.h"

namespace ct {
namespace {

using test::load_error;
using test::write_file;

constexpr const char* kFloatReason = "Embree works in float";

// An NFF scene: the view on lines 1-7, one light on line 8, then `body` from line 9.
std::string nff(const std::string& body, const std::string& up = "0 0 1", const std::string& bg = "") {
  return "v\nfrom 0 -12 1\nat 0 0 0\nup " + up + "\nangle 50\nhither 0\nresolution 8 8\nl -5 -10 8\n" + bg + body;
}

TEST(SceneRanges, NffHugeSpheresAmongOrdinaryOnesAreErrorsAtTheirLine) {
  // Left to Embree, these abort inside it (its BVH builder's assertion, or ray.valid()).
  std::string ordinary;
  for (int i = 0; i < 20; ++i) ordinary += "s " + std::to_string(i % 5) + " 0 " + std::to_string(i / 5) + " 0.4\n";
  const std::string e = load_error(
      write_file("huge.nff", nff(ordinary + "s 0 5 0 1e39\ns 1e300 0 0 1\ns 0 0 0 1e19\n")));
  EXPECT_CONTAINS(e, "huge.nff:29:1: error: the sphere's radius 1e+39 is out of range: " + std::string(kFloatReason));
  EXPECT_CONTAINS(e, "huge.nff:30:1: error: the sphere's center x = 1e+300 is out of range");
  EXPECT_CONTAINS(e, "huge.nff:31:1: error: the sphere's radius 1e+19 is out of range");
  EXPECT_CONTAINS(e, "at most 1e15");
}

TEST(SceneRanges, TheLargestValuesInsideTheRangeLoad) {
  const Scene s = load_scene(
      write_file("edge.nff", nff("s 0 1e15 0 1e15\ns -1e15 0 0 1\n", "0 0 1", "b 1e9 0 1e9\n")));
  EXPECT_EQ(s.spheres.size(), 2u);
  EXPECT_EQ(s.spheres[0].radius, kMaxCoordinate);
}

TEST(SceneRanges, OverflowingCoordinatesAreNotCalledParallelOrZeroArea) {
  // An up of 1e308 is out of range, not "parallel to the view direction"; a polygon of
  // 1e308 is not a dropped "zero area" polygon.
  const std::string up = load_error(write_file("up.nff", nff("s 0 0 0 1\n", "0 0 1e308")));
  EXPECT_EQ(up.find("parallel"), std::string::npos) << up;
  EXPECT_CONTAINS(up, "up.nff:1:1: error: the camera's up z = 1e+308 is out of range");
  try {
    load_scene(write_file("poly.nff", nff("p 3\n0 0 0\n1e308 0 0\n0 1e308 0\n")));
    ADD_FAILURE() << "loaded";
  } catch (const SceneError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.find("zero area"), std::string::npos) << m;
    EXPECT_CONTAINS(m, "poly.nff:9:1: error: the polygon's vertex 2 of 3: x = 1e+308 is out of range");
  }
  const std::string cyl = load_error(write_file("cyl.nff", nff("c 0 0 0 1 0 0 1e308 1\n")));
  EXPECT_EQ(cyl.find("too close"), std::string::npos) << cyl;
  EXPECT_CONTAINS(cyl, "cyl.nff:9:1: error: cylinder/cone (c): a coordinate or radius is out of range");
  const std::string json = load_error(write_file(
      "up.json", R"({"conetrace_scene": 1, "camera": {"from": [0, -5, 0], "at": [0, 0, 0], "up": [0, 0, 1e308]},
"shapes": []})"));
  EXPECT_EQ(json.find("parallel"), std::string::npos) << json;
  EXPECT_CONTAINS(json,
                  "up.json:1:78: error: the camera up [0, 0, 1e+308] is out of range: " + std::string(kFloatReason));
}

TEST(SceneRanges, ColoursAndIntensitiesBeyondFloatAreErrors) {
  // In float, the EXR's type, these are inf.
  const std::string n = load_error(
      write_file("bg.nff", nff("f 1e308 1 1 1 0 1 0 1\ns 0 0 0 1\n", "0 0 1", "b 1e308 0 0\n")));
  EXPECT_CONTAINS(n, "bg.nff:9:1: error: the background (red) 1e+308 is out of range: the image is stored in float");
  EXPECT_CONTAINS(n, "bg.nff:10:1: error: material 'f at line 10': the colour (red) 1e+308 is out of range");
  const std::string j = load_error(write_file("light.json", R"({"conetrace_scene": 1,
"camera": {"from": [0, -5, 0], "at": [0, 0, 0]},
"background": [0, 1e308, 0],
"lights": [{"type": "point", "position": [0, 0, 5], "intensity": 1e308},
           {"type": "point", "position": [0, 0, 5], "color": [1e5, 1, 1], "intensity": 1e5}],
"shapes": []})"));
  EXPECT_CONTAINS(j, "light.json:3:15: error: the scene background [0, 1e+308, 0] is out of range");
  EXPECT_CONTAINS(j, "light.json:4:66: error: the lights[0] intensity 1e+308 is out of range");
  EXPECT_CONTAINS(j, "light.json:5:12: error: the lights[1] color times its intensity is out of range");
}

TEST(SceneRanges, MeshCoordinatesAreCheckedAtTheirFace) {
  const std::string e = load_error(write_file("far.off", "OFF\n3 1 0\n0 0 0\n1e300 0 0\n0 1 0\n3 0 1 2\n"));
  EXPECT_CONTAINS(e, "far.off:6: error: the polygon's vertex 2 of 3: x = 1e+300 is out of range");
  // The default view made from that geometry is not reported as well.
  EXPECT_EQ(e.find("camera"), std::string::npos) << e;
}

TEST(SceneRanges, ValuesFromDefinesSaySo) {
  // A -D value that fails a check is reported as the -D value, not as the scene's "$name"
  // alone.
  const std::string text = R"({"conetrace_scene": 1, "params": {"r": 1, "c": [0, 0, 0]},
"camera": {"from": [0, -5, 0], "at": [0, 0, 0]},
"shapes": [{"type": "sphere", "center": "$c", "radius": "$r"}]})";
  const std::string path = write_file("defines.json", text);
  SceneLoadOptions o;
  o.defines["r"] = "1e39";
  EXPECT_CONTAINS(load_error(path, o),
                  "defines.json:3:57: error: -D r=1e39: the sphere radius 1e+39 is out of range");
  o.defines["r"] = "-1";
  EXPECT_CONTAINS(load_error(path, o), "defines.json:3:57: error: -D r=-1: the sphere radius must be > 0");
  o.defines = {{"c", "[0, 1e300, 0]"}};
  EXPECT_CONTAINS(load_error(path, o), "error: -D c=[0, 1e300, 0]: the sphere center [0, 1e+300, 0] is out of range");
  // From the file itself, no -D is named.
  o.defines.clear();
  const std::string own = load_error(
      write_file("own.json", std::string(text).replace(text.find("\"r\": 1"), 6, "\"r\": 1e39")), o);
  EXPECT_EQ(own.find("-D"), std::string::npos) << own;
}

}  // namespace
}  // namespace ct

namespace ct {
namespace {

// The same non-planar polygon in every format (NFF p and pp, JSON, OBJ) is split into
// triangles, with a warning naming where (polygon_fate).
TEST(PolygonRule, NonPlanarPolygonsAreSplitWithAWarningInEveryFormat) {
  const std::string quad = "0 0 0\n1 0 0\n1 1 0\n0 1 1\n";
  const Scene n = load_scene(test::write_file("np.nff", nff("p 4\n" + quad)));
  ASSERT_EQ(n.polygons.size(), 2u);
  EXPECT_EQ(n.polygons[0].count, 3u);
  ASSERT_FALSE(n.warnings.empty());
  EXPECT_CONTAINS(n.warnings[0], "np.nff:9:1: split a non-planar polygon (p)");
  const Scene pp = load_scene(
      test::write_file("npp.nff", nff("pp 4\n0 0 0 0 0 1\n1 0 0 0 0 1\n1 1 0 0 0 1\n0 1 1 0 0 1\n")));
  ASSERT_EQ(pp.polygons.size(), 2u);
  EXPECT_TRUE(pp.polygons[0].has_vertex_normals);
  EXPECT_EQ(pp.normals[pp.polygons[1].first].z, 1.0);
  const Scene j = load_scene(test::write_file("np.json", R"({"conetrace_scene": 1,
"camera": {"from": [0, -5, 0], "at": [0, 0, 0]},
"shapes": [{"type": "polygon", "vertices": [[0,0,0],[1,0,0],[1,1,0],[0,1,1]]}]})"));
  ASSERT_EQ(j.polygons.size(), 2u);
  bool warned = false;
  for (const std::string& w : j.warnings)
    warned = warned || w.find("np.json:3:12: split a non-planar polygon") != std::string::npos;
  EXPECT_TRUE(warned);
  const Scene m = load_scene(test::write_file("np.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 1\nf 1 2 3 4\n"));
  EXPECT_EQ(m.polygons.size(), 2u);
  // Planar within the tolerance: kept whole, no warning.
  const Scene flat = load_scene(test::write_file("flat.nff", nff("p 4\n0 0 0\n1 0 0\n1 1 0\n0 1 1e-9\n")));
  EXPECT_EQ(flat.polygons.size(), 1u);
  EXPECT_TRUE(flat.warnings.empty());
}

}  // namespace
}  // namespace ct
