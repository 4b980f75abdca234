#include "accel/embree_fatray.h"

#include <cmath>

#include "accel/cone_box.h"  // kCullSlack
#include "accel/embree_device.h"
#include "core/stats.h"

namespace ct {

namespace {

struct FatRayContext {
  RTCIntersectContext rtc;  // first, so that Embree's context pointer is ours
  const CandidateSink* sink;
};

void fat_bounds(const RTCBoundsFunctionArguments* args) {
  const FatRayCuller* f = static_cast<const FatRayCuller*>(args->geometryUserPtr);
  const Vec3& lo = f->grown_lo(args->primID);
  const Vec3& hi = f->grown_hi(args->primID);
  RTCBounds* b = args->bounds_o;
  b->lower_x = round_down(lo.x), b->lower_y = round_down(lo.y), b->lower_z = round_down(lo.z);
  b->upper_x = round_up(hi.x), b->upper_y = round_up(hi.y), b->upper_z = round_up(hi.z);
}

// Records every primitive whose grown box the axis ray pierces, for the caller's quick
// in/out test; never reports a hit, so that Embree keeps traversing to the end of the ray.
// No exact-box test in between: measured on SPD, 97-99% of these primitives pass it, and the
// in/out test that follows is about as cheap and strictly tighter.
void fat_intersect(const RTCIntersectFunctionNArguments* args) {
  if (!args->valid[0]) return;
  const FatRayContext* ctx = reinterpret_cast<const FatRayContext*>(args->context);
  (*ctx->sink)(args->primID);
}

}  // namespace

FatRayCuller::FatRayCuller(const Scene& scene, const Vec3& apex, double tan_spread)
    : apex_(apex), tan_spread_(tan_spread) {
  const Stopwatch clock;
  const uint32_t finite = static_cast<uint32_t>(scene.spheres.size() + scene.polygons.size());
  grown_lo_.resize(finite);
  grown_hi_.resize(finite);
  // The axis ray travels in float: its direction is off by up to ~1e-7 relative and its
  // origin by ~1e-7 of its magnitude, so the growth covers that too, or tiny cones would
  // lose candidates to rounding.
  const double float_slack = 4e-7;
  const double origin_slack = 1e-6 * (std::fabs(apex.x) + std::fabs(apex.y) + std::fabs(apex.z));
  for (uint32_t p = 0; p < finite; ++p) {
    const Box3 box = scene.prim_bounds(p);
    // Farthest corner from the apex: the cone's radius there bounds it over the box.
    const Vec3 far{std::fmax(std::fabs(box.lo.x - apex.x), std::fabs(box.hi.x - apex.x)),
                   std::fmax(std::fabs(box.lo.y - apex.y), std::fabs(box.hi.y - apex.y)),
                   std::fmax(std::fabs(box.lo.z - apex.z), std::fabs(box.hi.z - apex.z))};
    const double d = length(far);
    const double rho = d * (tan_spread * (1 + kCullSlack) + float_slack) + origin_slack;
    grown_lo_[p] = box.lo - Vec3{rho, rho, rho};
    grown_hi_[p] = box.hi + Vec3{rho, rho, rho};
  }
  EmbreeDevice& device = EmbreeDevice::instance();
  RTCScene s = rtcNewScene(device.get());
  // Robust traversal: Embree's box tests then never lose a box to float rounding.
  rtcSetSceneFlags(s, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(s, RTC_BUILD_QUALITY_HIGH);
  if (finite > 0) {
    RTCGeometry g = rtcNewGeometry(device.get(), RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(g, finite);
    rtcSetGeometryUserData(g, this);
    rtcSetGeometryBoundsFunction(g, &fat_bounds, this);
    rtcSetGeometryIntersectFunction(g, &fat_intersect);
    rtcCommitGeometry(g);
    rtcAttachGeometry(s, g);
    rtcReleaseGeometry(g);
  }
  rtcCommitScene(s);
  device.throw_on_error("building the fat-ray scene");
  // Embree keeps its own copy of the boxes.
  grown_lo_ = {};
  grown_hi_ = {};
  rtc_scene_ = s;
  build_s_ = clock.seconds();
}

FatRayCuller::~FatRayCuller() {
  if (rtc_scene_) rtcReleaseScene(rtc_scene_);
}

bool FatRayCuller::serves(const ConeFrame& cone) const {
  return cone.apex.x == apex_.x && cone.apex.y == apex_.y && cone.apex.z == apex_.z && cone.tan_a <= tan_spread_;
}

void FatRayCuller::candidates(const ConeFrame& cone, const CandidateSink& sink) const {
  FatRayContext ctx;
  rtcInitIntersectContext(&ctx.rtc);
  ctx.sink = &sink;
  RTCRayHit rh;
  rh.ray.org_x = static_cast<float>(cone.apex.x);
  rh.ray.org_y = static_cast<float>(cone.apex.y);
  rh.ray.org_z = static_cast<float>(cone.apex.z);
  rh.ray.dir_x = static_cast<float>(cone.frame.w.x);
  rh.ray.dir_y = static_cast<float>(cone.frame.w.y);
  rh.ray.dir_z = static_cast<float>(cone.frame.w.z);
  rh.ray.tnear = 0.0f;
  rh.ray.tfar = std::isfinite(cone.z_far) ? round_up(cone.z_far * (1 + 1e-6)) : INFINITY;
  rh.ray.time = 0;
  rh.ray.mask = ~0u;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(rtc_scene_, &ctx.rtc, &rh);
}

}  // namespace ct
