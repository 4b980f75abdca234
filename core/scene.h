// The scene model every loader fills and every stage reads: camera, materials, lights and
// three primitive families (spheres, polygons, infinite planes). Primitive ids are one
// index space: [0, S) spheres, [S, S+P) polygons, [S+P, S+P+L) planes.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "core/source_loc.h"
#include "core/util/resource_limits.h"
#include "core/vec3.h"

namespace ct {

// How `fov_deg` is measured. NFF's angle spans the centres of the outer pixel rows and
// columns, so pixel width = 2 tan(fov/2) / (res - 1); the usual convention spans the
// image edges, pixel width = 2 tan(fov/2) / res. Both apply to the larger image dimension.
enum class FovConvention { pixel_centers, image_edges };

// The camera as a scene file gives it; Camera (core/camera.h) is the pinhole model made
// from it for a render.
struct CameraSpec {
  Vec3 from{0, 0, 0};
  Vec3 at{0, 0, -1};
  Vec3 up{0, 0, 1};  // z up, as in every SPD scene and the JSON format's default
  double fov_deg = 45;
  FovConvention fov_convention = FovConvention::image_edges;
  int width = 512;
  int height = 512;
  double hither = 0;  // cones start this far from the eye along their axis
  SourceLoc loc;
  SourceLoc resolution_loc;  // where the scene gives its resolution (none: the default)
};

// A procedural checkerboard in a flat primitive's plane: squares `size` world units wide,
// laid out by the rule of shading/texture.h (scenes/FORMAT.md, "Textures").
struct CheckerTexture {
  Vec3 colors[2];
  double size = 1;  // > 0
};

struct Material {
  std::string name;
  Vec3 color{1, 1, 1};
  Vec3 emission{0, 0, 0};                 // added to what the lights give, whatever they are
  std::optional<CheckerTexture> checker;  // when set, replaces `color` as the diffuse albedo
  double kd = 1, ks = 0, shine = 1;
  // Mirror reflection (followed to RenderOptions::bounces): the reflected cone's weight
  // (NFF's Ks, which weighs the highlight too), and the half angle a dull reflection adds
  // to that cone, radians (the paper's figure 3: 0, 0.2 and 0.4).
  double reflect = 0, reflect_spread = 0;
  // Transmission (followed to RenderOptions::bounces as well): the share of the light that
  // passes the surface, split by Fresnel between the reflected and the refracted cone
  // (NFF's T), the index of refraction inside (NFF's, 1 where the SPD writes 0), and the
  // half angle translucency adds to the refracted cone, radians.
  double transmittance = 0, ior = 1, transmit_spread = 0;
  SourceLoc loc;
  // Nothing is seen through it: what it covers of a cone hides what lies behind.
  bool opaque() const { return transmittance <= 0; }
};

// Point lights are NFF's: `color` is what a surface facing them receives at any distance
// (unattenuated), unless `falloff` (a JSON light given by its power), when it is an
// intensity falling off as 1/d^2. A directional light's `color` is the irradiance on a
// surface facing it. A spherical light's `color` is its radiance: a surface facing it
// receives radiance * pi sin^2(a), where a is the angle its radius subtends.
enum class LightType : uint8_t { point, directional, sphere };

struct Light {
  LightType type = LightType::point;
  Vec3 position;        // point and sphere: the centre
  Vec3 direction;       // directional: unit, the way its light travels
  double radius = 0;    // sphere: > 0
  Vec3 color{1, 1, 1};  // see above, already scaled by the intensity, radiance or power
  bool falloff = false;
  bool casts_shadows = true;
  // A spherical light's emitter: the sphere primitive that shows it to cones and rays
  // (Scene::add_light_emitters), which its own shadows do not see.
  uint32_t emitter = UINT32_MAX;
  SourceLoc loc;
  bool visible = true;  // a spherical light gets an emitter
};

struct Sphere {
  Vec3 center;
  double radius = 1;            // always > 0
  bool inside_visible = false;  // NFF's negative radius: only the inside is seen
  uint32_t material = 0;
};

// Polygon::plane_group of a polygon that merges with no other (core/plane_groups.h).
constexpr uint32_t kNoPlaneGroup = UINT32_MAX;

// Polygon::surface of a polygon that is an object of its own.
constexpr uint32_t kNoSurface = UINT32_MAX;

// A planar polygon (triangles included) over the scene's vertex pool.
struct Polygon {
  uint32_t first = 0;  // index of the first vertex in Scene::vertices
  uint32_t count = 0;  // >= 3
  uint32_t material = 0;
  bool has_vertex_normals = false;  // NFF "pp": Scene::normals[first .. first+count)
  Vec3 normal;                      // unit geometric normal (Newell), set by finalize()
  Vec3 bound_center;                // bounding sphere, set by finalize()
  double bound_radius = 0;
  bool convex = false;                   // set by finalize(); enables the edge-plane in/out test and
                                         // makes the polygon float triangles in the Embree ray scene
  uint32_t plane_group = kNoPlaneGroup;  // set by finalize(): see core/plane_groups.h
  uint32_t surface = kNoSurface;         // the tessellated cylinder or cone this is a facet of
};

// One tessellated cylinder or cone: the object its facets belong to (Scene::surfaces).
// Open at both ends, as in NFF; the ends are disks of the facets' circumradius.
struct TessellatedSurface {
  Vec3 base, top;                    // centres of its two ends
  Vec3 axis;                         // unit, from base to top
  double base_rho = 0, top_rho = 0;  // circumradius of the facets' ring there (0: a point)
  bool outward = true;               // facets face outward (NFF's negative radii: inward)
  Vec3 bound_center;                 // bounding sphere of all its facets, set by finalize()
  double bound_radius = 0;
  // As the scene gave it, for writing it back (Scene.to_dict in the Python package): the
  // true radii (negative when only the inside is visible) and the number of facets.
  double base_radius = 0, top_radius = 0;
  int segments = 0;
};

struct Plane {
  Vec3 point;
  Vec3 normal;  // unit
  uint32_t material = 0;
};

enum class PrimKind : uint8_t { sphere, polygon, plane };

// One callable from several lambdas, for Scene::visit: Overloaded{[](const Sphere&) {...}, ...}.
template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
// Spelled out: clang 14 (the fuzz build's compiler) does not deduce an aggregate's arguments.
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

// A render option the scene asks for (JSON "render": {"bounces": 4}): its default for this
// scene, which an option given explicitly (CLI flag, Python keyword) overrides. Checked and
// applied by tools/render_api (apply_scene_defaults), which knows the options.
struct SceneRenderDefault {
  std::string name;  // as written, '-' read as '_': "bounces", "min_contribution"
  std::variant<bool, long long, double, std::string> value;  // a number integral and below 2^53: long long
  SourceLoc loc;                                             // the value's
  SourceLine line;                                           // its line, for the caret of a message
};

struct Scene {
  std::string path;
  CameraSpec camera;
  Vec3 background{0, 0, 0};
  // The sky's radiance for ambient light (JSON "ambient": {"color"}), the same from every
  // direction; what reaches a point of it is the renderer's (--ambient, shading/ambient.h).
  Vec3 ambient{0, 0, 0};
  SourceLoc background_loc;
  std::vector<Material> materials;
  std::vector<Light> lights;
  std::vector<Sphere> spheres;
  std::vector<Polygon> polygons;
  std::vector<Plane> planes;
  std::vector<Vec3> vertices;
  std::vector<Vec3> normals;  // parallel to `vertices` (zero where a polygon has none)
  // Where each primitive was defined (same order as the arrays above).
  std::vector<SourceLoc> sphere_locs, polygon_locs, plane_locs;
  std::vector<TessellatedSurface> surfaces;         // indexed by Polygon::surface (append_tessellated_cone)
  std::vector<SceneRenderDefault> render_defaults;  // JSON "render", in file order
  std::vector<std::string> warnings;                // printed by the CLI after loading
  std::vector<std::string> mesh_files;              // every mesh file read (the CLI's outputs must not overwrite one)

  // Cylinders and cones (NFF "c", JSON) turned into polygons: one TessellatedSurface each.
  int tessellated_cylinders() const { return static_cast<int>(surfaces.size()); }
  uint32_t prim_count() const { return static_cast<uint32_t>(spheres.size() + polygons.size() + planes.size()); }
  // Where each family starts in the id space; the planes come last, so [0, first_plane())
  // holds every finite primitive.
  uint32_t first_polygon() const { return static_cast<uint32_t>(spheres.size()); }
  uint32_t first_plane() const { return static_cast<uint32_t>(spheres.size() + polygons.size()); }
  // Calls f with the primitive's own record (a const Sphere&, Polygon& or Plane&) and
  // returns what it returns: the one place that turns a primitive id into its family.
  // Inline, and a compare or two per call, as kind() is: fit for every candidate of a cone.
  template <class F>
  decltype(auto) visit(uint32_t prim, F&& f) const {
    if (prim < first_polygon()) return f(spheres[prim]);
    if (prim < first_plane()) return f(polygons[prim - first_polygon()]);
    return f(planes[prim - first_plane()]);
  }
  // The polygon's record, or null for a primitive of another family.
  const Polygon* as_polygon(uint32_t prim) const {
    return prim >= first_polygon() && prim < first_plane() ? &polygons[prim - first_polygon()] : nullptr;
  }
  PrimKind kind(uint32_t prim) const {
    if (prim < first_polygon()) return PrimKind::sphere;
    if (prim < first_plane()) return PrimKind::polygon;
    return PrimKind::plane;
  }
  // Index within its own family.
  uint32_t local_index(uint32_t prim) const {
    if (prim < first_polygon()) return prim;
    if (prim < first_plane()) return prim - first_polygon();
    return prim - first_plane();
  }
  uint32_t material_of(uint32_t prim) const {
    return visit(prim, [](const auto& p) { return p.material; });
  }
  bool opaque(uint32_t prim) const { return materials[material_of(prim)].opaque(); }  // its material
  // Whether any material lets light through (a loop over the materials: ask once).
  bool any_transmissive() const {
    for (const Material& m : materials)
      if (!m.opaque()) return true;
    return false;
  }
  const SourceLoc& loc_of(uint32_t prim) const;
  const Vec3* polygon_vertices(const Polygon& p) const { return vertices.data() + p.first; }

  // Bytes the scene's arrays hold (their sizes; the loaders check it against --max-memory).
  uint64_t memory_bytes() const;
  // Computes polygon normals, bounding spheres, plane groups and surface bounds. Loaders
  // call it once at the end.
  void finalize();
  // Gives every visible spherical light its emitter: a sphere of its radius with a material
  // that only emits its radiance (named "<light N>"). Loaders call it before finalize(),
  // after every other sphere: the emitters are the last spheres.
  void add_light_emitters();
  // Bounds of one primitive (a plane's are all of space).
  Box3 prim_bounds(uint32_t prim) const;
  // Bounds of everything finite (planes excluded).
  Box3 finite_bounds() const;
};

struct SceneLoadOptions {
  int cylinder_segments = 16;                    // facets around an NFF cylinder or cone
  std::map<std::string, std::string> defines;    // -D key=value
  uint64_t max_memory = default_memory_limit();  // --max-memory: files and scene arrays
};

// Loads .json, .nff, .obj, .ply or .off by extension. Throws SceneError (file:line:col).
Scene load_scene(const std::string& path, const SceneLoadOptions& options = {});
// The same from a scene's text (.json or .nff by the extension of `name`, which names it in
// messages): the Python package's scenes given as dicts.
Scene load_scene_text(const std::string& text, const std::string& name, const SceneLoadOptions& options = {});

}  // namespace ct
