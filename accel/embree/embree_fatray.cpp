#include "accel/embree/embree_fatray.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "accel/cone_box.h"  // kCullSlack
#include "accel/embree/embree_device.h"
#include "accel/fat_prism.h"
#include "core/util/stats.h"

namespace ct {

namespace {

// One axis ray or a packet of them: ray id i (RTCRay::id) belongs to cones[i] and
// collects into found[i].
struct FatRayContext {
  RTCIntersectContext rtc;  // first, so that Embree's context pointer is ours
  const FatRayCuller* owner;
  const ConeFrame* cones;
  std::vector<uint32_t>* found;  // a ray may cross several faces of a polygon's prism
};

void sphere_bounds(const RTCBoundsFunctionArguments* args) {
  const FatRayCuller* f = static_cast<const FatRayCuller*>(args->geometryUserPtr);
  const Box3& box = f->sphere_box(args->primID);
  RTCBounds* b = args->bounds_o;
  b->lower_x = round_down(box.lo.x), b->lower_y = round_down(box.lo.y), b->lower_z = round_down(box.lo.z);
  b->upper_x = round_up(box.hi.x), b->upper_y = round_up(box.hi.y), b->upper_z = round_up(box.hi.z);
}

// Embree found the sphere's grown box on the axis ray; keep the sphere if the axis, from
// the apex to the far depth, passes within r + rho of its centre (in double). Never reports
// a hit, so that Embree traverses to the end of the ray.
void sphere_occluded(const RTCOccludedFunctionNArguments* args) {
  const FatRayContext* ctx = reinterpret_cast<const FatRayContext*>(args->context);
  const Sphere& s = ctx->owner->scene().spheres[args->primID];
  const double reach = s.radius + ctx->owner->sphere_rho(s);
  for (unsigned i = 0; i < args->N; ++i) {
    if (!args->valid[i]) continue;
    const unsigned lane = RTCRayN_id(args->ray, args->N, i);
    const ConeFrame& cone = ctx->cones[lane];
    const Vec3 oc = s.center - cone.apex;
    const double t = std::clamp(dot(oc, cone.frame.w), 0.0, cone.z_far);
    const Vec3 perp = oc - cone.frame.w * t;
    if (dot(perp, perp) <= reach * reach) ctx->found[lane].push_back(args->primID);
  }
}

// An axis ray crossed a face of a polygon's prism: record the polygon, reject the hit.
void prism_filter(const RTCFilterFunctionNArguments* args) {
  const FatRayContext* ctx = reinterpret_cast<const FatRayContext*>(args->context);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    const unsigned lane = RTCRayN_id(args->ray, args->N, i);
    ctx->found[lane].push_back(ctx->owner->prim_of_prism_quad(RTCHitN_primID(args->hit, args->N, i)));
    args->valid[i] = 0;
  }
}

// Each polygon once (a ray may cross two faces of its prism at their common edge), in
// primitive order.
void sort_unique(std::vector<uint32_t>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

}  // namespace

FatRayCuller::FatRayCuller(const Scene& scene, const Vec3& apex, double tan_spread)
    : scene_(scene), apex_(apex), tan_spread_(tan_spread) {
  const Stopwatch clock;
  // The axis ray travels in float: its origin is off by up to ~1e-7 of its magnitude and
  // its direction by ~1e-7 relative, so rho covers that too, or tiny cones would lose
  // candidates to rounding (see rho_at).
  origin_slack_ = 1e-6 * (std::fabs(apex.x) + std::fabs(apex.y) + std::fabs(apex.z));
  EmbreeDevice& device = EmbreeDevice::instance();
  RTCScene s = rtcNewScene(device.get());
  // Robust traversal: Embree's box tests then never lose a box to float rounding.
  rtcSetSceneFlags(s, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(s, RTC_BUILD_QUALITY_HIGH);
  if (!scene.spheres.empty()) attach_spheres(s);
  PrismQuads prisms;
  for (uint32_t i = 0; i < scene.polygons.size(); ++i) add_prism(i, prisms);
  if (!prisms.quads.empty()) attach_prisms(s, prisms);
  rtcCommitScene(s);
  device.throw_on_error("building the fat-ray scene");
  sphere_boxes_ = {};  // Embree keeps its own copy of the boxes
  rtc_scene_ = s;
  build_s_ = clock.seconds();
}

void FatRayCuller::attach_spheres(RTCSceneTy* s) {
  sphere_boxes_.reserve(scene_.spheres.size());
  for (const Sphere& sp : scene_.spheres) {
    const double reach = sp.radius + sphere_rho(sp);
    sphere_boxes_.push_back({sp.center - Vec3{reach, reach, reach}, sp.center + Vec3{reach, reach, reach}});
  }
  RTCGeometry g = rtcNewGeometry(EmbreeDevice::instance().get(), RTC_GEOMETRY_TYPE_USER);
  rtcSetGeometryUserPrimitiveCount(g, static_cast<unsigned>(scene_.spheres.size()));
  rtcSetGeometryUserData(g, this);
  rtcSetGeometryBoundsFunction(g, &sphere_bounds, this);
  rtcSetGeometryOccludedFunction(g, &sphere_occluded);
  rtcCommitGeometry(g);
  rtcAttachGeometry(s, g);
  rtcReleaseGeometry(g);
}

void FatRayCuller::add_prism(uint32_t polygon, PrismQuads& out) {
  const Polygon& poly = scene_.polygons[polygon];
  const uint32_t prim = scene_.first_polygon() + polygon;
  const Box3 box = scene_.prim_bounds(prim);
  // Farthest corner from the apex: the family's cone radius there bounds it over the
  // polygon. The prism's corners are stored in float and Embree tests the ray against
  // them in float: 1e-6 of the coordinates' magnitude covers both roundings.
  const Vec3 far{std::fmax(std::fabs(box.lo.x - apex_.x), std::fabs(box.hi.x - apex_.x)),
                 std::fmax(std::fabs(box.lo.y - apex_.y), std::fabs(box.hi.y - apex_.y)),
                 std::fmax(std::fabs(box.lo.z - apex_.z), std::fabs(box.hi.z - apex_.z))};
  const double vertex_slack = 1e-6 * max_abs(box);
  const double rho = rho_at(length(far)) + vertex_slack;
  FatPrism prism;  // a degenerate polygon's is its grown box
  if (!make_fat_prism({scene_.polygon_vertices(poly), poly.count}, poly.normal, rho, &prism))
    prism = make_box_prism({box.lo - Vec3{rho, rho, rho}, box.hi + Vec3{rho, rho, rho}});
  // An apex inside (or at rounding distance of) the prism may see no face before the
  // far depth: such a polygon goes to every cone.
  if (prism.contains(apex_, 2 * (vertex_slack + origin_slack_))) always_.push_back(prim);
  const uint32_t base = static_cast<uint32_t>(out.verts.size() / 3);
  for (const Vec3& p : prism.points)
    out.verts.insert(out.verts.end(), {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)});
  // Only the faces the apex sees: every axis ray enters the prism through one of them,
  // and the others would only double Embree's filter calls (measured: the closed prism
  // made mount and tetra 1.15x slower, these faces alone are as fast as grown boxes).
  // A ray through an edge between two front faces must hit one of them: the faces share
  // their float corners, and Embree's robust mode is meant for exactly that (rays through
  // the shared edges of neighbours; the conservativeness test aims cones at polygon edges
  // and vertices). A ray through an edge with a back face enters no deeper than that
  // edge, so it cannot reach the polygon's rho-neighbourhood, vertex_slack inside every
  // face.
  for (uint32_t t : prism.quads_facing(apex_, 2 * (vertex_slack + origin_slack_))) out.quads.push_back(base + t);
  prism_prim_.resize(out.quads.size() / 4, prim);
}

void FatRayCuller::attach_prisms(RTCSceneTy* s, const PrismQuads& prisms) {
  EmbreeDevice& device = EmbreeDevice::instance();
  RTCGeometry g = rtcNewGeometry(device.get(), RTC_GEOMETRY_TYPE_QUAD);
  const size_t nv = prisms.verts.size() / 3, nt = prisms.quads.size() / 4;
  void* vb = rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), nv);
  void* ib = rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT4, 4 * sizeof(uint32_t), nt);
  device.throw_on_error("allocating the fat-ray prisms");
  std::memcpy(vb, prisms.verts.data(), prisms.verts.size() * sizeof(float));
  std::memcpy(ib, prisms.quads.data(), prisms.quads.size() * sizeof(uint32_t));
  rtcSetGeometryUserData(g, this);
  rtcSetGeometryOccludedFilterFunction(g, &prism_filter);
  rtcCommitGeometry(g);
  rtcAttachGeometry(s, g);
  rtcReleaseGeometry(g);
}

FatRayCuller::~FatRayCuller() {
  if (rtc_scene_) rtcReleaseScene(rtc_scene_);
}

double FatRayCuller::rho_at(double distance) const {
  const double float_slack = 4e-7;  // the float axis direction's rounding, relative
  return distance * (tan_spread_ * (1 + kCullSlack) + float_slack) + origin_slack_;
}

double FatRayCuller::sphere_rho(const Sphere& s) const { return rho_at(length(s.center - apex_) + s.radius); }

bool FatRayCuller::serves(const ConeFrame& cone) const {
  return cone.apex.x == apex_.x && cone.apex.y == apex_.y && cone.apex.z == apex_.z && cone.tan_a <= tan_spread_;
}

void FatRayCuller::candidates(const ConeFrame& cone, const CandidateSink& sink) const {
  thread_local std::vector<uint32_t> found;
  found.assign(always_.begin(), always_.end());
  FatRayContext ctx;
  rtcInitIntersectContext(&ctx.rtc);
  ctx.owner = this;
  ctx.cones = &cone;
  ctx.found = &found;
  RTCRay r;
  r.org_x = static_cast<float>(cone.apex.x);
  r.org_y = static_cast<float>(cone.apex.y);
  r.org_z = static_cast<float>(cone.apex.z);
  r.dir_x = static_cast<float>(cone.frame.w.x);
  r.dir_y = static_cast<float>(cone.frame.w.y);
  r.dir_z = static_cast<float>(cone.frame.w.z);
  r.tnear = 0.0f;
  r.tfar = axis_tfar(cone);
  r.time = 0;
  r.mask = ~0u;
  r.id = 0;
  r.flags = 0;
  rtcOccluded1(rtc_scene_, &ctx.rtc, &r);
  sort_unique(found);
  for (uint32_t p : found) sink(p);
}

void FatRayCuller::candidates(const ConeFrame* cones, int n, std::vector<uint32_t>* found) const {
  // Neighbouring pixels' axis rays as one coherent packet: Embree traverses the BVH for
  // all of them at once, 1.3-1.7x faster than ray by ray on the mesh scenes and balls
  // (BENCHMARKS.md). The rays are the same floats as candidates()'s, so the robust
  // traversal finds the same prisms.
  FatRayContext ctx;
  rtcInitIntersectContext(&ctx.rtc);
  ctx.rtc.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  ctx.owner = this;
  ctx.cones = cones;
  ctx.found = found;
  alignas(32) int valid[kPacket];
  alignas(32) RTCRay8 r;
  for (int i = 0; i < kPacket; ++i) {
    const ConeFrame& cone = cones[i < n ? i : 0];
    valid[i] = i < n ? -1 : 0;
    if (i < n) found[i].assign(always_.begin(), always_.end());
    r.org_x[i] = static_cast<float>(cone.apex.x);
    r.org_y[i] = static_cast<float>(cone.apex.y);
    r.org_z[i] = static_cast<float>(cone.apex.z);
    r.dir_x[i] = static_cast<float>(cone.frame.w.x);
    r.dir_y[i] = static_cast<float>(cone.frame.w.y);
    r.dir_z[i] = static_cast<float>(cone.frame.w.z);
    r.tnear[i] = 0.0f;
    r.tfar[i] = axis_tfar(cone);
    r.time[i] = 0;
    r.mask[i] = ~0u;
    r.id[i] = static_cast<unsigned>(i);
    r.flags[i] = 0;
  }
  rtcOccluded8(valid, rtc_scene_, &ctx.rtc, &r);
  for (int i = 0; i < n; ++i) sort_unique(found[i]);
}

float FatRayCuller::axis_tfar(const ConeFrame& cone) {
  return std::isfinite(cone.z_far) ? round_up(cone.z_far * (1 + 1e-6)) : INFINITY;
}

}  // namespace ct
