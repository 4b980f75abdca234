// Meshes given directly: the sample files load with the right counts and a default view;
// broken ones give file:line:col errors.
#include <cmath>

#include "core/scene.h"
#include "core/scene_io/polygon_util.h"
#include "tests/unit/core/scene_io/test_scene_io_helpers.h"

namespace ct {
namespace {

using test::data_path;
using test::load_error;

TEST(Mesh, CubeObj) {
  const Scene s = load_scene(data_path("cube.obj"));
  ASSERT_EQ(s.polygons.size(), 6u);
  for (const Polygon& p : s.polygons) {
    EXPECT_EQ(p.count, 4u);
    // Outward normals: away from the cube's centre.
    EXPECT_GT(dot(p.normal, p.bound_center - Vec3{0.5, 0.5, 0.5}), 0);
  }
  EXPECT_EQ(s.materials.size(), 1u);
  ASSERT_EQ(s.lights.size(), 1u);
  EXPECT_TRUE(s.warnings.empty());
  // The default view looks at the box centre from direction (1, -2, 1).
  const Vec3 dir = normalize(s.camera.from - s.camera.at);
  EXPECT_NEAR(s.camera.at.x, 0.5, 1e-12);
  EXPECT_NEAR(dir.y, -2 / std::sqrt(6.0), 1e-12);
  EXPECT_EQ(s.camera.up.z, 1);
  EXPECT_EQ(*s.polygon_locs[0].file, data_path("cube.obj"));
  EXPECT_EQ(s.polygon_locs[0].line, 12);
  EXPECT_EQ(s.polygon_locs[5].line, 17);
}

TEST(Mesh, TetraOffAndQuadPly) {
  const Scene t = load_scene(data_path("tetra.off"));
  EXPECT_EQ(t.polygons.size(), 4u);
  EXPECT_EQ(t.vertices.size(), 12u);
  EXPECT_EQ(t.polygon_locs[3].line, 11);
  const Scene q = load_scene(data_path("quad.ply"));
  ASSERT_EQ(q.polygons.size(), 1u);
  EXPECT_EQ(q.polygon_locs[0].line, 15);
  EXPECT_EQ(q.polygons[0].count, 4u);
  const Scene b = load_scene(data_path("triangle_binary.ply"));
  ASSERT_EQ(b.polygons.size(), 1u);
  EXPECT_EQ(b.polygons[0].count, 3u);
  EXPECT_EQ(b.polygon_locs[0].line, 0);  // binary: the file only
}

TEST(Mesh, NonPlanarFacesAreSplitDegenerateOnesDropped) {
  const Scene s = load_scene(data_path("nonplanar.obj"));
  ASSERT_EQ(s.polygons.size(), 3u);  // the planar quad + 2 triangles
  EXPECT_EQ(s.polygons[0].count, 4u);
  EXPECT_EQ(s.polygons[1].count, 3u);
  ASSERT_EQ(s.warnings.size(), 2u);
  EXPECT_CONTAINS(s.warnings[0], "nonplanar.obj:12: dropped 1 degenerate (zero-area) face");
  EXPECT_CONTAINS(s.warnings[1], "nonplanar.obj:11: split 1 non-planar face of the mesh into triangles");
  EXPECT_EQ(s.polygon_locs[0].line, 10);
  EXPECT_EQ(s.polygon_locs[2].line, 11);
}

TEST(Mesh, EarClippingHandlesNonConvexFaces) {
  // A U shape (area 5), slightly non-planar: a fan from vertex 0 would fold over.
  const Vec3 u[] = {{0, 0, 0}, {3, 0, 0}, {3, 2, 0}, {2, 2, 0.01}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0.01}, {0, 2, 0}};
  bool fallback = true;
  const std::vector<uint32_t> tris = triangulate_mesh_face(u, 8, fallback);
  EXPECT_FALSE(fallback);
  ASSERT_EQ(tris.size(), 6u * 3u);
  double area = 0;
  for (size_t k = 0; k < tris.size(); k += 3) {
    const Vec3 a = u[tris[k]], b = u[tris[k + 1]], c = u[tris[k + 2]];
    const double z = cross(b - a, c - a).z;  // all counterclockwise seen from +z
    EXPECT_GT(z, 0);
    area += 0.5 * z;
  }
  EXPECT_NEAR(area, 5, 1e-9);
  EXPECT_TRUE(polygon_is_degenerate(u, 2));
  EXPECT_GT(polygon_relative_nonplanarity(u, 8), 1e-3);
}

TEST(MeshErrors, TextFormatsNameTheLine) {
  const std::string n = load_error(data_path("bad_number.obj"));
  EXPECT_CONTAINS(n, "bad_number.obj:2:5: error: expected a number for the y coordinate, got 'zero'");
  EXPECT_CONTAINS(load_error(data_path("nan_vertex.obj")), "nan_vertex.obj:3:5");
  EXPECT_CONTAINS(load_error(data_path("nan_vertex.obj")), "not finite");
  const std::string i = load_error(data_path("bad_index.obj"));
  EXPECT_CONTAINS(i, "bad_index.obj:5:7");
  EXPECT_CONTAINS(i, "out of range");
  const std::string t = load_error(data_path("truncated.off"));
  EXPECT_CONTAINS(t, "truncated.off:8:");
  EXPECT_CONTAINS(t, "the file ends after 2 of 4 faces (header at line 1)");
  const std::string h = load_error(data_path("huge_count.off"));
  EXPECT_CONTAINS(h, "huge_count.off:2:1");
  EXPECT_CONTAINS(h, "more than a");
  EXPECT_CONTAINS(load_error(data_path("bad_face.off")), "bad_face.off:6:1");
  EXPECT_CONTAINS(load_error(data_path("bad_face.off")), "absurd");
  EXPECT_CONTAINS(load_error(data_path("bad_value.ply")),
                  "bad_value.ply:11:5: error: expected a number for the z in element 'vertex' row 2 of 3");
  EXPECT_CONTAINS(load_error(data_path("bad_index.ply")), "bad_index.ply:13:7");
  EXPECT_CONTAINS(load_error(data_path("truncated_binary.ply")), "the file ends in element 'face' row 1 of 1");
  const std::string g = load_error(data_path("garbage.obj"));
  EXPECT_CONTAINS(g, "garbage.obj:");
  EXPECT_LT(g.size(), 1000u);
}

TEST(MeshErrors, EmptyAndMissing) {
  EXPECT_CONTAINS(load_error(test::write_file("empty.obj", "")), "the mesh file is empty");
  EXPECT_CONTAINS(load_error(test::write_file("empty.off", "")), "the mesh file is empty");
  EXPECT_CONTAINS(load_error(test::write_file("empty.ply", "")), "the mesh file is empty");
  EXPECT_CONTAINS(load_error(test::write_file("nofaces.obj", "v 0 0 0\n")), "no faces");
  std::string garbage;
  for (int i = 0; i < 20000; ++i) garbage += static_cast<char>((i * 7919 + 5) % 256);
  for (const char* name : {"garbage.off", "garbage.ply", "garbage2.obj"}) {
    const std::string e = load_error(test::write_file(name, garbage));
    EXPECT_CONTAINS(e, name);
    EXPECT_LT(e.size(), 1000u);
  }
  // A binary PLY whose header claims more rows than the file holds.
  EXPECT_CONTAINS(load_error(test::write_file("lying.ply",
                                              "ply\nformat binary_little_endian 1.0\n"
                                              "element vertex 100000000\nproperty float x\n"
                                              "property float y\nproperty float z\nend_header\n")),
                  "lying.ply:3: error: element 'vertex' declares 100000000 rows");
  EXPECT_CONTAINS(load_error("/no/such/mesh.OBJ"), "No such file or directory");
  SceneLoadOptions o;
  o.defines["x"] = "1";
  EXPECT_CONTAINS(load_error(data_path("cube.obj"), o), "mesh files have no parameters");
}

// What the whole file lacks is reported where the file ends ("at end of file"), 1:1 when it
// is empty; a binary PLY's bad value at the header line that declares its property.
TEST(MeshErrors, WholeFileProblemsHaveALine) {
  EXPECT_CONTAINS(load_error(test::write_file("empty2.obj", "")), "empty2.obj:1:1: error: the mesh file is empty");
  EXPECT_CONTAINS(load_error(test::write_file("empty2.off", "")), "empty2.off:1:1: error: the mesh file is empty");
  EXPECT_CONTAINS(load_error(test::write_file("empty2.ply", "")), "empty2.ply:1:1: error: the mesh file is empty");
  EXPECT_CONTAINS(load_error(test::write_file("vertex_only.obj", "v 0 0 0\n")),
                  "vertex_only.obj:1:8: error: at end of file: the mesh has no faces, only a vertex");
  EXPECT_CONTAINS(load_error(test::write_file("comment_only.obj", "# nothing\n\n")),
                  "comment_only.obj:2:1: error: at end of file: the mesh has no faces and no vertices");
  EXPECT_CONTAINS(load_error(test::write_file("comment_only.off", "# nothing")),
                  "comment_only.off:1:10: error: at end of file: expected an OFF header");
  EXPECT_CONTAINS(load_error(test::write_file("no_vertex_element.ply",
                                              "ply\nformat ascii 1.0\nelement face 0\nend_header\n")),
                  "no_vertex_element.ply:4:1: error: the PLY header ends without a vertex element");
  EXPECT_CONTAINS(load_error(test::write_file("short_header.off", std::string("OFF BINARY\n\0\0\0\1", 15))),
                  "short_header.off:1:1: error: the binary OFF file ends in its header");
  EXPECT_CONTAINS(load_error(test::write_file("flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n")),
                  "flat.obj:4: error: every face of the mesh is degenerate (zero area)");

  std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n";
  const size_t data = ply.size();
  const float xyz[9] = {0, 0, 0, std::nanf(""), 0, 0, 0, 1, 0};
  ply.append(reinterpret_cast<const char*>(xyz), sizeof xyz);
  const std::string e = load_error(test::write_file("nan_binary.ply", ply));
  EXPECT_CONTAINS(e,
                  "nan_binary.ply:4:16: error: x is not finite in element 'vertex' row 2 of 3 "
                  "(binary data at byte " +
                      std::to_string(data + 12) +
                      "; the line shown declares property 'x')\n    property float x\n"
                      "                   ^");
  EXPECT_CONTAINS(load_error(data_path("truncated_binary.ply")), "truncated_binary.ply:");
  // CGAL's reader fails, giving no reason, on a float property beyond float's range.
  EXPECT_CONTAINS(load_error(test::write_file("huge_float.ply",
                                              "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                                              "property float y\nproperty double z\nelement face 1\n"
                                              "property list uchar int vertex_indices\nend_header\n"
                                              "0 0 1e300\n1 -1e300 0\n0 1 0\n3 0 1 2\n")),
                  "huge_float.ply:11:3: error: expected a float for the y in element 'vertex' row 2 of 3 "
                  "(declared at line 3), got '-1e300', beyond a float's range");
}

TEST(MeshErrors, ObjNormalsAreChecked) {
  const std::string head = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  EXPECT_CONTAINS(load_error(test::write_file("inf_normal.obj", head + "vn 0 -inf 1\nf 1 2 3\n")),
                  "inf_normal.obj:4:6: error: expected a number for the j component of the normal "
                  "(vn), got '-inf', which is not finite");
  EXPECT_CONTAINS(load_error(test::write_file("short_normal.obj", head + "vn 0 1\nf 1 2 3\n")),
                  "short_normal.obj:4:1: error: a normal (vn) needs i j k, got 2 numbers");
  EXPECT_CONTAINS(load_error(test::write_file("long_normal.obj", head + "vn 0 0 1 1\nf 1 2 3\n")),
                  "long_normal.obj:4:10: error: a normal (vn) has 3 components");
  EXPECT_EQ(load_scene(test::write_file("normal.obj", head + "vn 0 0 1\nf 1 2 3\n")).polygons.size(), 1u);
}

}  // namespace
}  // namespace ct
