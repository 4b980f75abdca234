#include "accel/embree/embree_ray_scene.h"

#include <cmath>
#include <stdexcept>

#include "accel/embree/embree_device.h"
#include "core/limits.h"
#include "core/util/stats.h"

namespace ct {

// User geometry (spheres, and polygons that are not convex): `geometryUserPtr` is the
// table from Embree's primID to our prim id; intersections run in double.
struct UserPrimTable {
  const Scene* scene;
  std::vector<uint32_t> prims;
  // Embree tests these boxes against the ray in float: its origin is off by up to ~6e-8
  // of its magnitude and its direction by ~6e-8 relative, so the boxes grow by 1e-6 of the
  // scene's magnitude, or a ray that hits in double could miss the box (measured: shadows
  // inside a sphere of radius 1e15 differed from brute force's).
  double slack = 0;
};

namespace {

// Our context rides in front of Embree's (Embree passes the pointer back to callbacks).
struct RayContext {
  RTCIntersectContext rtc;
  const EmbreeRayScene* owner;
  const Ray* ray;  // the double-precision ray
  uint32_t self;
  double sphere_t;  // exact t of the best sphere hit so far
  uint32_t sphere_prim;
  uint64_t tests = 0;  // our exact primitive tests that Embree's traversal asked for
};

void user_bounds(const RTCBoundsFunctionArguments* args) {
  const UserPrimTable* u = static_cast<const UserPrimTable*>(args->geometryUserPtr);
  const uint32_t prim = u->prims[args->primID];
  Box3 box = u->scene->prim_bounds(prim);
  const Vec3 slack{u->slack, u->slack, u->slack};
  box.lo -= slack;
  box.hi += slack;
  RTCBounds* b = args->bounds_o;
  b->lower_x = round_down(box.lo.x), b->lower_y = round_down(box.lo.y), b->lower_z = round_down(box.lo.z);
  b->upper_x = round_up(box.hi.x), b->upper_y = round_up(box.hi.y), b->upper_z = round_up(box.hi.z);
}

void user_intersect(const RTCIntersectFunctionNArguments* args) {
  if (!args->valid[0]) return;
  RayContext* ctx = reinterpret_cast<RayContext*>(args->context);
  RTCRayHit* rh = reinterpret_cast<RTCRayHit*>(args->rayhit);
  const UserPrimTable* u = static_cast<const UserPrimTable*>(args->geometryUserPtr);
  const uint32_t prim = u->prims[args->primID];
  ++ctx->tests;
  RayHit h;
  h.t = ctx->sphere_t;
  Ray ray = *ctx->ray;
  ray.t_max = std::fmin(ray.t_max, static_cast<double>(rh->ray.tfar) * (1 + 1e-6));
  if (!intersect_primitive(*u->scene, prim, ray, &h)) return;
  ctx->sphere_t = h.t;
  ctx->sphere_prim = prim;
  rh->ray.tfar = static_cast<float>(h.t);
  rh->hit.geomID = args->geomID;
  rh->hit.primID = args->primID;
  rh->hit.Ng_x = static_cast<float>(h.normal.x);
  rh->hit.Ng_y = static_cast<float>(h.normal.y);
  rh->hit.Ng_z = static_cast<float>(h.normal.z);
  rh->hit.u = rh->hit.v = 0;
  rh->hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
}

void user_occluded(const RTCOccludedFunctionNArguments* args) {
  if (!args->valid[0]) return;
  RayContext* ctx = reinterpret_cast<RayContext*>(args->context);
  RTCRay* r = reinterpret_cast<RTCRay*>(args->ray);
  const UserPrimTable* u = static_cast<const UserPrimTable*>(args->geometryUserPtr);
  ++ctx->tests;
  if (occludes(*u->scene, u->prims[args->primID], *ctx->ray, ctx->self)) r->tfar = -INFINITY;
}

// A polygon cannot shadow its own point, nor any point of its own plane: reject those
// triangles for the ray leaving it (as occludes() does for brute force).
void triangle_occlusion_filter(const RTCFilterFunctionNArguments* args) {
  const RayContext* ctx = reinterpret_cast<const RayContext*>(args->context);
  const uint32_t prim = ctx->owner->prim_of_triangle(RTCHitN_primID(args->hit, args->N, 0));
  if (prim == ctx->self || starts_in_plane_of(ctx->owner->scene(), prim, ctx->ray->origin)) args->valid[0] = 0;
}

// Embree traces in float: an origin rounded to float can sit a hair below a curved
// surface and hit the neighbouring float triangle at t ~ 1e-7 |origin|. With float
// triangles, rays start that far out; without, every answer comes from the exact tests,
// which take the ray's own t_min, and Embree only needs not to cut boxes short.
float float_safe_tnear(const Ray& r, bool float_triangles) {
  if (!float_triangles) return round_down(std::fmax(r.t_min, 0.0));
  const double m = std::fmax(std::fabs(r.origin.x), std::fmax(std::fabs(r.origin.y), std::fabs(r.origin.z)));
  return static_cast<float>(std::fmax(r.t_min, 1e-6 * m));
}

RTCRay to_rtc(const Ray& r, bool float_triangles) {
  // Embree asserts on rays beyond its float range (ray.valid(): about 1.8e18): scenes are
  // kept far inside it (core/scene_io/scene_ranges.h), so a ray out there is a bug to report.
  const double m = std::fmax(std::fabs(r.origin.x), std::fmax(std::fabs(r.origin.y), std::fabs(r.origin.z)));
  if (!(m <= kEmbreeSafeMagnitude) || !is_finite(r.dir) || std::isnan(r.t_min) || std::isnan(r.t_max))
    throw std::runtime_error("a ray beyond the range Embree traces in float (origin magnitude " + std::to_string(m) +
                             "): the loaders' range check should have kept the scene within it");
  RTCRay o;
  o.org_x = static_cast<float>(r.origin.x);
  o.org_y = static_cast<float>(r.origin.y);
  o.org_z = static_cast<float>(r.origin.z);
  o.dir_x = static_cast<float>(r.dir.x);
  o.dir_y = static_cast<float>(r.dir.y);
  o.dir_z = static_cast<float>(r.dir.z);
  o.tnear = float_safe_tnear(r, float_triangles);
  o.tfar = std::isfinite(r.t_max) ? round_up(r.t_max) : INFINITY;
  o.time = 0;
  o.mask = ~0u;
  o.id = 0;
  o.flags = 0;
  return o;
}

}  // namespace

namespace {

// How far Embree's boxes around user geometry grow: 1e-6 of the magnitude of where rays
// start and what they pass (see UserPrimTable::slack).
double user_box_slack(const Scene& scene) {
  Box3 reach = scene.finite_bounds();
  reach.extend(scene.camera.from);
  for (const Light& l : scene.lights) reach.extend(l.position);
  return reach.empty() ? 0 : 1e-6 * max_abs(reach);
}

// The float triangles of convex polygons, fanned from their first vertex.
struct FloatTriangles {
  std::vector<float> verts;
  std::vector<uint32_t> indices;
};

void add_fan(const Scene& scene, const Polygon& p, FloatTriangles& out) {
  const uint32_t base = static_cast<uint32_t>(out.verts.size() / 3);
  for (uint32_t k = 0; k < p.count; ++k) {
    const Vec3& v = scene.vertices[p.first + k];
    out.verts.push_back(static_cast<float>(v.x));
    out.verts.push_back(static_cast<float>(v.y));
    out.verts.push_back(static_cast<float>(v.z));
  }
  for (uint32_t k = 1; k + 1 < p.count; ++k) out.indices.insert(out.indices.end(), {base, base + k, base + k + 1});
}

// Attaches the triangles to s; returns their geometry id.
unsigned attach_triangles(RTCScene s, const FloatTriangles& tris) {
  EmbreeDevice& device = EmbreeDevice::instance();
  RTCGeometry g = rtcNewGeometry(device.get(), RTC_GEOMETRY_TYPE_TRIANGLE);
  float* vb = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), tris.verts.size() / 3));
  unsigned* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                3 * sizeof(unsigned), tris.indices.size() / 3));
  if (!vb || !ib) device.throw_on_error("allocating triangle buffers");
  std::copy(tris.verts.begin(), tris.verts.end(), vb);
  std::copy(tris.indices.begin(), tris.indices.end(), ib);
  rtcSetGeometryOccludedFilterFunction(g, &triangle_occlusion_filter);
  rtcCommitGeometry(g);
  const unsigned id = rtcAttachGeometry(s, g);
  rtcReleaseGeometry(g);
  return id;
}

// Attaches the user primitives to s, intersected by our kernels; returns their geometry id.
unsigned attach_user_geometry(RTCScene s, UserPrimTable* user) {
  RTCGeometry g = rtcNewGeometry(EmbreeDevice::instance().get(), RTC_GEOMETRY_TYPE_USER);
  rtcSetGeometryUserPrimitiveCount(g, static_cast<unsigned>(user->prims.size()));
  rtcSetGeometryUserData(g, user);
  rtcSetGeometryBoundsFunction(g, &user_bounds, user);
  rtcSetGeometryIntersectFunction(g, &user_intersect);
  rtcSetGeometryOccludedFunction(g, &user_occluded);
  rtcCommitGeometry(g);
  const unsigned id = rtcAttachGeometry(s, g);
  rtcReleaseGeometry(g);
  return id;
}

}  // namespace

EmbreeRayScene::EmbreeRayScene(const Scene& scene, bool float_triangles) : scene_(scene) {
  const Stopwatch clock;
  EmbreeDevice& device = EmbreeDevice::instance();
  RTCScene s = rtcNewScene(device.get());
  rtcSetSceneBuildQuality(s, RTC_BUILD_QUALITY_HIGH);

  user_ = std::make_unique<UserPrimTable>();
  user_->scene = &scene;
  user_->slack = user_box_slack(scene);
  for (uint32_t i = 0; i < scene.spheres.size(); ++i) user_->prims.push_back(i);
  FloatTriangles tris;
  for (uint32_t i = 0; i < scene.polygons.size(); ++i) {
    const Polygon& p = scene.polygons[i];
    const uint32_t prim = scene.first_polygon() + i;
    // Convex polygons become a fan of Embree triangles; the rest (the SPD gears'
    // 144-vertex faces) stay exact polygons as user geometry, so no triangulation can
    // change a ray's hit.
    if (!float_triangles || !p.convex) {
      user_->prims.push_back(prim);
      continue;
    }
    add_fan(scene, p, tris);
    tri_prim_.resize(tris.indices.size() / 3, prim);
  }
  if (!tri_prim_.empty()) tri_geom_ = attach_triangles(s, tris);
  if (!user_->prims.empty()) user_geom_ = attach_user_geometry(s, user_.get());
  rtcCommitScene(s);
  device.throw_on_error("building the ray scene");
  rtc_scene_ = s;
  build_s_ = clock.seconds();
}

size_t EmbreeRayScene::user_count() const { return user_->prims.size(); }

EmbreeRayScene::~EmbreeRayScene() {
  if (rtc_scene_) rtcReleaseScene(rtc_scene_);
}

bool EmbreeRayScene::closest(const Ray& ray, RayHit* hit, uint64_t* tests) const {
  RayContext ctx;
  rtcInitIntersectContext(&ctx.rtc);
  ctx.owner = this;
  ctx.ray = &ray;
  ctx.self = UINT32_MAX;
  ctx.sphere_t = INFINITY;
  ctx.sphere_prim = UINT32_MAX;
  RTCRayHit rh;
  rh.ray = to_rtc(ray, tri_geom_ != ~0u);
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(rtc_scene_, &ctx.rtc, &rh);
  bool any = false;
  if (rh.hit.geomID == user_geom_ && user_geom_ != ~0u) {
    RayHit h;
    h.t = INFINITY;
    any = intersect_primitive(scene_, ctx.sphere_prim, ray, &h);
    if (any && h.t < hit->t) *hit = h;
  } else if (rh.hit.geomID == tri_geom_ && tri_geom_ != ~0u) {
    const uint32_t prim = tri_prim_[rh.hit.primID];
    RayHit h;
    h.t = INFINITY;
    Ray wide = ray;
    if (!intersect_primitive(scene_, prim, wide, &h)) {
      // Float said hit, double says a hair outside an edge: keep Embree's answer.
      h.t = rh.ray.tfar;
      h.prim = prim;
      h.point = ray.origin + ray.dir * h.t;
      const Vec3 n = normalize(Vec3{rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z});
      h.normal = facing(n, ray.dir);
    }
    if (h.t < hit->t) {
      *hit = h;
      any = true;
    }
  }
  // Infinite planes are outside the BVH.
  for (uint32_t p = scene_.first_plane(); p < scene_.prim_count(); ++p)
    any |= intersect_primitive(scene_, p, ray, hit);
  if (tests) *tests += ctx.tests + (scene_.prim_count() - scene_.first_plane());
  return any;
}

bool EmbreeRayScene::occluded(const Ray& ray, uint32_t self, uint64_t* tests) const {
  for (uint32_t p = scene_.first_plane(); p < scene_.prim_count(); ++p) {
    if (tests) ++*tests;
    if (occludes(scene_, p, ray, self)) return true;
  }
  RayContext ctx;
  rtcInitIntersectContext(&ctx.rtc);
  ctx.owner = this;
  ctx.ray = &ray;
  ctx.self = self;
  RTCRay r = to_rtc(ray, tri_geom_ != ~0u);
  rtcOccluded1(rtc_scene_, &ctx.rtc, &r);
  if (tests) *tests += ctx.tests;
  return r.tfar == -INFINITY;
}

}  // namespace ct
