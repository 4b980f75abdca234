// JSON scenes: the examples load, every field lands where it should, "$name" params and
// -D overrides work, and every error names file:line:col and what was expected.
#include <cmath>
#include <filesystem>

#include "core/scene.h"
#include "tests/unit/core/scene_io/test_scene_io_helpers.h"

namespace ct {
namespace {

using test::load_error;
using test::write_file;

// A scene around `shapes` (a JSON array body) with one material "m" and `extra` root keys.
std::string scene_text(const std::string& shapes, const std::string& extra = "") {
  return "{\n\"conetrace_scene\": 1,\n"
         "\"camera\": {\"from\": [0, -5, 0], \"at\": [0, 0, 0]},\n"
         "\"materials\": {\"m\": {\"color\": [1, 0, 0]}},\n"
         "\"lights\": [{\"type\": \"point\", \"position\": [0, -5, 5]}],\n" +
         extra + "\"shapes\": [\n" + shapes + "\n]}\n";
}
// Shapes start on line 7 (line 8 with one line of extra keys).
std::string json_error(const std::string& name, const std::string& shapes, const std::string& extra = "",
                       const SceneLoadOptions& o = {}) {
  return load_error(write_file(name, scene_text(shapes, extra)), o);
}

TEST(JsonScene, ExampleScenesLoad) {
  // Every scene in the repository (the lead's and scenes/examples).
  int n = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(CT_SOURCE_DIR "/scenes")) {
    if (e.path().extension() != ".json" || e.path().filename() == "scene.schema.json") continue;
    SCOPED_TRACE(e.path().string());
    const Scene s = load_scene(e.path().string());
    EXPECT_GT(s.prim_count(), 0u);
    ++n;
  }
  EXPECT_GE(n, 2);
}

// The same files check_schema.py validates: the loader must agree with the schema.
TEST(JsonScene, SchemaCasesAgreeWithTheLoader) {
  int cases = 0;
  for (const auto& e : std::filesystem::directory_iterator(CT_SOURCE_DIR "/tests/data/schema")) {
    const std::string name = e.path().filename().string();
    SCOPED_TRACE(name);
    ++cases;
    if (name.rfind("valid_", 0) == 0) {
      EXPECT_NO_THROW(load_scene(e.path().string()));
    } else {
      EXPECT_THROW(load_scene(e.path().string()), SceneError);
    }
  }
  EXPECT_GE(cases, 20);
}

TEST(JsonScene, AllShapesExample) {
  const Scene s = load_scene(CT_SOURCE_DIR "/scenes/examples/all_shapes.json");
  EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
  EXPECT_EQ(s.camera.from.x, 6);  // "$eye"
  EXPECT_EQ(s.camera.width, 640);
  EXPECT_EQ(s.camera.height, 480);
  EXPECT_EQ(s.camera.fov_deg, 40);
  EXPECT_EQ(s.camera.fov_convention, FovConvention::image_edges);
  EXPECT_EQ(s.camera.hither, 0.01);
  EXPECT_EQ(s.background.z, 0.2);
  ASSERT_EQ(s.spheres.size(), 2u);
  EXPECT_EQ(s.spheres[0].radius, 0.6);
  EXPECT_EQ(s.spheres[0].center.z, 0.6);
  EXPECT_EQ(s.materials[s.spheres[0].material].name, "gold");
  ASSERT_EQ(s.planes.size(), 1u);
  EXPECT_EQ(s.planes[0].normal.z, 1);
  EXPECT_EQ(s.tessellated_cylinders(), 2);
  // 1 polygon + 2 x 16 facets + 5 pyramid faces.
  EXPECT_EQ(s.polygons.size(), 1u + 32u + 5u);
  EXPECT_EQ(s.polygon_locs.size(), s.polygons.size());
  ASSERT_EQ(s.lights.size(), 2u);
  EXPECT_NEAR(s.lights[0].color.x, 0.8, 1e-15);
  EXPECT_TRUE(s.lights[0].casts_shadows);
  EXPECT_FALSE(s.lights[1].casts_shadows);
  EXPECT_EQ(s.sphere_locs[0].line, 32);
  EXPECT_EQ(s.sphere_locs[0].col, 5);
  const Material& glass = s.materials[s.spheres[1].material];
  EXPECT_EQ(glass.transmittance, 0.8);
  EXPECT_EQ(glass.ior, 1.5);
  // The cone has no material: the default, white with kd 1.
  const Material& d = s.materials[s.polygons[1 + 16].material];
  EXPECT_EQ(d.color.x, 1);
  EXPECT_EQ(d.kd, 1);
}

TEST(JsonScene, MinimalDefaults) {
  const Scene s = load_scene(CT_SOURCE_DIR "/scenes/examples/minimal.json");
  EXPECT_EQ(s.camera.up.z, 1);
  EXPECT_EQ(s.camera.fov_deg, 45);
  EXPECT_EQ(s.camera.width, 512);
  EXPECT_EQ(s.camera.fov_convention, FovConvention::image_edges);
  EXPECT_EQ(s.background.x, 0);
  EXPECT_EQ(s.lights[0].color.y, 1);
  EXPECT_TRUE(s.lights[0].casts_shadows);
}

TEST(JsonScene, MeshTransformApplies) {
  const std::string dir = CT_SOURCE_DIR "/tests/data/";
  const std::string shapes = "{\"type\": \"mesh\", \"file\": \"" + dir +
                             "tetra.off\", \"transform\": {\"scale\": [2, 3, 4], \"rotate\": {\"axis\": [0, 0, 1], "
                             "\"deg\": 90}, \"translate\": [10, 0, 0]}}";
  const Scene s = load_scene(write_file("mesh.json", scene_text(shapes)));
  ASSERT_EQ(s.polygons.size(), 4u);
  // Vertex (1,0,0) -> scale (2,0,0) -> rotate 90 about z (0,2,0) -> translate (10,2,0).
  bool found = false;
  for (const Vec3& v : s.vertices)
    found = found || (std::fabs(v.x - 10) < 1e-12 && std::fabs(v.y - 2) < 1e-12 && v.z == 0);
  EXPECT_TRUE(found);
  EXPECT_EQ(s.polygon_locs[0].line, 8);  // the face's line in tetra.off
  EXPECT_NE(s.polygon_locs[0].file->find("tetra.off"), std::string::npos);
}

TEST(JsonScene, ParamsAndDefines) {
  const std::string extra = "\"params\": {\"r\": 1, \"c\": [1, 2, 3], \"mat\": \"m\"},\n";
  const std::string shapes = "{\"type\": \"sphere\", \"center\": \"$c\", \"radius\": \"$r\", \"material\": \"$mat\"}";
  const std::string path = write_file("params.json", scene_text(shapes, extra));
  const Scene s = load_scene(path);
  EXPECT_EQ(s.spheres[0].radius, 1);
  EXPECT_EQ(s.spheres[0].center.y, 2);
  SceneLoadOptions o;
  o.defines["r"] = "2";
  o.defines["c"] = "[4, 5, 6]";
  const Scene t = load_scene(path, o);
  EXPECT_EQ(t.spheres[0].radius, 2);
  EXPECT_EQ(t.spheres[0].center.z, 6);
  ASSERT_EQ(t.warnings.size(), 2u);
  EXPECT_CONTAINS(t.warnings[1], "-D r=2 overrides r = 1 at ");
  EXPECT_CONTAINS(t.warnings[1], "params.json:6:12");
  EXPECT_CONTAINS(t.warnings[0], "-D c=[4, 5, 6] overrides c = [1, 2, 3]");
  // A value that is not JSON is a string: here a type error at the use, naming both.
  SceneLoadOptions bad;
  bad.defines["r"] = "big";
  const std::string e = load_error(path, bad);
  EXPECT_CONTAINS(e, "params.json:8:46");
  EXPECT_CONTAINS(e, "expected a number for the sphere radius, got the string 'big'");
  EXPECT_CONTAINS(e, "-D r=big");
  SceneLoadOptions unknown;
  unknown.defines["radius"] = "2";
  const std::string u = load_error(path, unknown);
  EXPECT_CONTAINS(u, "params.json:6:11");
  EXPECT_CONTAINS(u, "-D radius=2 names no declared param; declared params: c, mat, r");
}

TEST(JsonSceneErrors, UndefinedParam) {
  const std::string e = json_error("undef.json",
                                   "{\"type\": \"sphere\", \"center\": [0, 0, 0], "
                                   "\"radius\": \"$radius\"}",
                                   "\"params\": {\"r\": 1},\n");
  EXPECT_CONTAINS(e, "undef.json:8:51");
  EXPECT_CONTAINS(e, "undefined param '$radius'; declared params: r");
}

TEST(JsonSceneErrors, UnknownKeysListTheValidOnes) {
  const std::string e = json_error("keys.json",
                                   "{\"type\": \"sphere\", \"center\": [0, 0, 0], "
                                   "\"radus\": 1}");
  EXPECT_CONTAINS(e, "keys.json:7:41");
  EXPECT_CONTAINS(e, "unknown key 'radus' in sphere shapes[0]; did you mean 'radius'?");
  EXPECT_CONTAINS(e, "valid keys: type, center, radius, material, inside_visible");
  EXPECT_CONTAINS(e, "lacks the required key 'radius'");  // both problems reported
  const std::string r = load_error(write_file("rootkey.json", "{\"conetrace_scene\": 1, \"cam\": {}}"));
  EXPECT_CONTAINS(r, "rootkey.json:1:24: error: unknown key 'cam' in the scene");
  EXPECT_CONTAINS(r, "valid keys: $schema, conetrace_scene, params, camera");
  EXPECT_CONTAINS(json_error("type.json", "{\"type\": \"sphear\"}"),
                  "unknown shape type \"sphear\" in shapes[0]; did you mean 'sphere'?");
}

TEST(JsonSceneErrors, UnknownMaterial) {
  const std::string e = json_error("mat.json",
                                   "{\"type\": \"sphere\", \"center\": [0, 0, 0], "
                                   "\"radius\": 1, \"material\": \"gold\"}");
  EXPECT_CONTAINS(e, "mat.json:7:66");
  EXPECT_CONTAINS(e, "unknown material 'gold'");
  EXPECT_CONTAINS(e, "defined materials: m");
}

TEST(JsonSceneErrors, ValuesAndRanges) {
  EXPECT_CONTAINS(json_error("r0.json", "{\"type\": \"sphere\", \"center\": [0,0,0], \"radius\": 0}"),
                  "r0.json:7:49: error: the sphere radius must be > 0");
  EXPECT_CONTAINS(json_error("rn.json", "{\"type\": \"sphere\", \"center\": [0,0,0], \"radius\": -1}"),
                  "inside_visible");
  EXPECT_CONTAINS(json_error("c2.json", "{\"type\": \"sphere\", \"center\": [0,0], \"radius\": 1}"),
                  "expected an array of 3 numbers for the sphere center, got an array of 2");
  EXPECT_CONTAINS(json_error("cs.json", "{\"type\": \"sphere\", \"center\": [0,\"x\",0], \"radius\": 1}"),
                  "cs.json:7:33: error: expected a number for the sphere center[1], got the string 'x'");
  EXPECT_CONTAINS(json_error("nan.json", "{\"type\": \"sphere\", \"center\": [0,NaN,0], \"radius\": 1}"),
                  "nan.json:7:33");
  EXPECT_CONTAINS(json_error("big.json", "{\"type\": \"sphere\", \"center\": [0,1e999,0], \"radius\": 1}"),
                  "out of range");
  EXPECT_CONTAINS(json_error("pn.json", "{\"type\": \"plane\", \"point\": [0,0,0], \"normal\": [0,0,0]}"),
                  "pn.json:7:47: error: the plane normal is zero");
  EXPECT_CONTAINS(json_error("p2.json", "{\"type\": \"polygon\", \"vertices\": [[0,0,0],[1,0,0]]}"),
                  "a polygon needs at least 3 vertices, got 2");
  EXPECT_CONTAINS(json_error("cyl.json",
                             "{\"type\": \"cylinder\", \"base\": [0,0,0], \"apex\": "
                             "[0,0,0], \"radius\": 1}"),
                  "coincide");
  EXPECT_CONTAINS(json_error("cone.json",
                             "{\"type\": \"cone\", \"base\": [0,0,0], \"apex\": "
                             "[0,0,1], \"base_radius\": 0, \"apex_radius\": 0}"),
                  "both zero");
  EXPECT_CONTAINS(json_error("bool.json",
                             "{\"type\": \"sphere\", \"center\": [0,0,0], \"radius\": 1, "
                             "\"inside_visible\": 1}"),
                  "expected true or false");
}

// A scene whose line 4 is `"materials": {<materials>},` and whose shapes are a plane with
// material "m" (line 7) and `more` shapes.
std::string material_scene(const std::string& name, const std::string& materials, const std::string& more = "") {
  return write_file(name,
                    "{\n\"conetrace_scene\": 1,\n"
                    "\"camera\": {\"from\": [0, -5, 0], \"at\": [0, 0, 0]},\n"
                    "\"materials\": {" +
                        materials +
                        "},\n"
                        "\"lights\": [{\"type\": \"point\", \"position\": [0, -5, 5]}],\n"
                        "\"shapes\": [\n"
                        "{\"type\": \"plane\", \"point\": [0, 0, 0], \"normal\": [0, 0, 1], \"material\": \"m\"}" +
                        more + "\n]}\n");
}

TEST(JsonScene, EmissionAndCheckerLoad) {
  const Scene s = load_scene(
      material_scene("checker.json",
                     "\"m\": {\"emission\": [0.5, 2, 0], \"texture\": {\"type\": \"checker\", "
                     "\"colors\": [[1, 0, 0], [0, 0, 1]], \"size\": 0.25}}, \"n\": {}",
                     ",\n{\"type\": \"sphere\", \"center\": [0, 0, 0], \"radius\": 1, \"material\": \"n\"}")
          .substr(0));
  ASSERT_EQ(s.materials.size(), 2u);
  const Material& m = s.materials[s.planes[0].material];
  EXPECT_EQ(m.emission.x, 0.5);
  EXPECT_EQ(m.emission.y, 2);
  ASSERT_TRUE(m.checker.has_value());
  EXPECT_EQ(m.checker->colors[0].x, 1);
  EXPECT_EQ(m.checker->colors[1].z, 1);
  EXPECT_EQ(m.checker->size, 0.25);
  const Material& n = s.materials[s.spheres[0].material];
  EXPECT_EQ(n.emission.x, 0);  // the defaults: no emission, no texture
  EXPECT_EQ(n.emission.z, 0);
  EXPECT_FALSE(n.checker.has_value());
}

TEST(JsonSceneErrors, EmissionAndTextureValues) {
  auto err = [](const std::string& name, const std::string& materials, const std::string& more = "") {
    return load_error(material_scene(name, materials, more));
  };
  EXPECT_CONTAINS(err("em2.json", "\"m\": {\"emission\": [1, 1]}"),
                  "em2.json:4:33: error: expected an array of 3 numbers for the material 'm' emission, got an array "
                  "of 2");
  EXPECT_CONTAINS(err("emn.json", "\"m\": {\"emission\": [1, -1, 0]}"),
                  "emn.json:4:33: error: the material 'm' emission [1, -1, 0] is out of range");
  const std::string tex = "\"m\": {\"texture\": {\"type\": \"checker\", \"colors\": ";
  EXPECT_CONTAINS(err("tc1.json", tex + "[[1, 1, 1]]}}"),
                  "tc1.json:4:62: error: expected an array of 2 colours [[r, g, b], [r, g, b]] for the material 'm' "
                  "texture colors, got an array of 1");
  EXPECT_CONTAINS(err("tc4.json", tex + "[[1, 1, 1], [0, 0]]}}"),
                  "tc4.json:4:74: error: expected an array of 3 numbers for the material 'm' texture colors[1], got "
                  "an array of 2");
  EXPECT_CONTAINS(err("tcr.json", tex + "[[1, 1, 1], [0, 0, 2e9]]}}"),
                  "tcr.json:4:74: error: the material 'm' "
                  "texture colors[1] [0, 0, 2e+09] is out of "
                  "range");
  EXPECT_CONTAINS(err("tsn.json", tex + "[[1, 1, 1], [0, 0, 0]], \"size\": -1}}"),
                  "tsn.json:4:94: error: the material 'm' texture size must be > 0 (world units a square), got -1");
  EXPECT_CONTAINS(err("ts0.json", tex + "[[1, 1, 1], [0, 0, 0]], \"size\": 0}}"), "size must be > 0");
  EXPECT_CONTAINS(err("tty.json", "\"m\": {\"texture\": {\"type\": \"marble\", \"colors\": [[1, 1, 1], [0, 0, 0]]}}"),
                  "tty.json:4:41: error: unknown texture type the string 'marble' in material 'm'; valid types: "
                  "checker");
  EXPECT_CONTAINS(
      err("tkey.json", tex + "[[1, 1, 1], [0, 0, 0]], \"scale\": 2}}"),
      "tkey.json:4:86: error: unknown key 'scale' in the material 'm' texture; valid keys: type, colors, size");
  EXPECT_CONTAINS(err("tnone.json", "\"m\": {\"texture\": {\"type\": \"checker\"}}"),
                  "material 'm' texture lacks the required key 'colors'");
  const std::string sphere = err(
      "tsph.json", tex + "[[1, 1, 1], [0, 0, 0]]}}",
      ",\n{\"type\": \"sphere\", \"center\": [0, 0, 0], \"radius\": 1, \"material\": \"m\"}");
  EXPECT_CONTAINS(sphere,
                  "tsph.json:8:66: error: the material 'm' of sphere shapes[1] has a checker texture: checker "
                  "needs a plane or polygon");
}

TEST(JsonSceneErrors, DegeneratePolygonIsAWarning) {
  const Scene s = load_scene(write_file(
      "deg.json", scene_text("{\"type\": \"polygon\", \"vertices\": [[0,0,0],[1,1,1],[2,2,2]]},\n"
                             "{\"type\": \"sphere\", \"center\": [0,0,0], \"radius\": 1, \"material\": \"m\"}")));
  EXPECT_EQ(s.polygons.size(), 0u);
  ASSERT_FALSE(s.warnings.empty());
  EXPECT_CONTAINS(s.warnings[0], "deg.json:7:1: dropped a degenerate polygon");
}

TEST(JsonSceneErrors, CameraSpec) {
  auto cam = [](const std::string& c) {
    return load_error(write_file("cam.json", "{\"conetrace_scene\": 1,\n\"camera\": {" + c + "},\n\"shapes\": []}"));
  };
  EXPECT_CONTAINS(cam("\"from\": [0,0,1], \"at\": [0,0,0], \"fov_deg\": 180"), "cam.json:2:55");
  EXPECT_CONTAINS(cam("\"from\": [0,0,1], \"at\": [0,0,0], \"fov_deg\": 180"), "(0, 180)");
  EXPECT_CONTAINS(cam("\"from\": [0,0,1], \"at\": [0,0,0], \"up\": [0,1,0], \"resolution\": [0, 5]"),
                  "width must be an integer 1..16384, got 0");
  EXPECT_CONTAINS(cam("\"from\": [0,0,1], \"at\": [0,0,0], \"up\": [0,1,0], \"resolution\": [64, 99999]"),
                  "cam.json:2:78");
  EXPECT_CONTAINS(cam("\"from\": [0,0,1], \"at\": [0,0,0], \"up\": [0,1,0], \"resolution\": [64.5, 9]"), "integer");
  EXPECT_CONTAINS(cam("\"from\": [0,0,1], \"at\": [0,0,0]"), "parallel");
  EXPECT_CONTAINS(cam("\"at\": [0,0,0]"), "cam.json:2:11: error: camera lacks the required key 'from'");
  EXPECT_CONTAINS(cam("\"from\": [0,0,1], \"at\": [0,0,0], \"up\": [0,1,0], \"fov_convention\": \"edges\""),
                  "\"image_edges\" or \"pixel_centers\"");
}

TEST(JsonSceneErrors, DocumentLevel) {
  EXPECT_CONTAINS(load_error(write_file("empty.json", "")), "empty.json:1:1: error: the file is empty");
  EXPECT_CONTAINS(load_error(write_file("arr.json", "[]")), "a scene is a JSON object");
  EXPECT_CONTAINS(load_error(write_file("nover.json", "{\"camera\": {}, \"shapes\": []}")),
                  "lacks the required key 'conetrace_scene'");
  EXPECT_CONTAINS(load_error(write_file("v2.json", "{\"conetrace_scene\": 2}")),
                  "v2.json:1:21: error: unsupported conetrace_scene version 2");
  EXPECT_CONTAINS(load_error(write_file("dup.json", "{\"conetrace_scene\": 1,\n \"conetrace_scene\": 1}")),
                  "dup.json:2:2: error: duplicate key 'conetrace_scene' (first at 1:2)");
  const std::string deep = "{\"conetrace_scene\": 1, \"params\": {\"x\": " + std::string(5000, '[') +
                           std::string(5000, ']') + "}}";
  EXPECT_CONTAINS(load_error(write_file("deep.json", deep)), "nesting deeper than 200");
  std::string garbage;
  for (int i = 0; i < 5000; ++i) garbage += static_cast<char>((i * 7919 + 13) % 256);
  const std::string g = load_error(write_file("garbage.json", garbage));
  EXPECT_CONTAINS(g, "garbage.json:1:");
  EXPECT_LT(g.size(), 1000u);
}

TEST(JsonSceneErrors, SeveralErrorsAtOnce) {
  const std::string e = json_error(
      "many.json",
      "{\"type\": \"sphere\", \"center\": [0,0,0], \"radius\": 0},\n"
      "{\"type\": \"sphere\", \"center\": [0,0,0], \"radius\": 1, \"material\": \"x\"},\n"
      "{\"type\": \"box\"}");
  EXPECT_CONTAINS(e, "many.json:7:49");
  EXPECT_CONTAINS(e, "many.json:8:64");
  EXPECT_CONTAINS(e, "many.json:9:10");
}

TEST(JsonSceneErrors, MeshProblemsPointAtBothFiles) {
  const std::string shapes = "{\"type\": \"mesh\", \"file\": \"" CT_SOURCE_DIR "/tests/data/bad_number.obj\"}";
  const std::string e = json_error("badmesh.json", shapes);
  EXPECT_CONTAINS(e, "bad_number.obj:2:5");
  EXPECT_CONTAINS(e, "badmesh.json:7:1");
  const std::string m = json_error("nomesh.json", "{\"type\": \"mesh\", \"file\": \"missing.obj\"}");
  EXPECT_CONTAINS(m, "missing.obj");
  EXPECT_CONTAINS(m, "No such file or directory");
  EXPECT_CONTAINS(json_error("ext.json", "{\"type\": \"mesh\", \"file\": \"x.stl\"}"),
                  "must end in .obj, .ply or .off");
}

}  // namespace
}  // namespace ct
