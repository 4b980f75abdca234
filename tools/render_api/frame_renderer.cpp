#include "tools/render_api/frame_renderer.h"

#include <cmath>
#include <string>

#include "core/limits.h"
#include "core/util/stats.h"
#include "shading/integrator.h"
#include "shading/render_setup.h"

namespace ct::api {

namespace {

double max_abs(const Vec3& p) { return std::fmax(std::fabs(p.x), std::fmax(std::fabs(p.y), std::fabs(p.z))); }

bool finite_within(const Vec3& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && max_abs(p) <= kMaxCoordinate;
}

// The loaders check a scene's own camera (core/scene_io/scene_ranges.cpp); a path's cameras
// come from elsewhere and get the same limits, and must be able to look somewhere.
void check_path_camera(const CameraSpec& c, size_t i) {
  const std::string frame = "frame " + std::to_string(i) + "'s camera: ";
  if (!finite_within(c.from) || !finite_within(c.at) || !finite_within(c.up))
    throw UsageError(frame + "every coordinate must be finite and within 1e15");
  const Vec3 forward = c.at - c.from;
  if (!(length(forward) > 0)) throw UsageError(frame + "from and at are the same point");
  if (!(length(cross(normalize(forward), c.up)) > 1e-9))
    throw UsageError(frame + "up is zero or along the view direction");
  if (!(c.fov_deg > 0 && c.fov_deg < 180)) throw UsageError(frame + "fov_deg must lie in (0, 180)");
}

// Puts the scene's camera back however the frame ends.
class CameraSwap {
 public:
  CameraSwap(Scene& scene, const CameraSpec& c) : scene_(scene), saved_(scene.camera) { scene.camera = c; }
  ~CameraSwap() { scene_.camera = saved_; }
  CameraSwap(const CameraSwap&) = delete;
  CameraSwap& operator=(const CameraSwap&) = delete;

 private:
  Scene& scene_;
  CameraSpec saved_;
};

CullingHints hints_for(const Camera& camera, const RenderSettings& s) {
  return {camera.eye(), camera.tan_spread(), s.ray_precision == RayPrecision::float_triangles};
}

}  // namespace

FrameRenderer::FrameRenderer(Scene& scene, const RenderSettings& s, uint64_t max_memory, std::vector<CameraSpec> path)
    : scene_(scene), settings_(s), path_(std::move(path)) {
  if (path_.empty()) throw UsageError("a batch needs at least one frame");
  for (size_t i = 0; i < path_.size(); ++i) check_path_camera(path_[i], i);
  RenderSettings build = s;
  // `auto` chooses by the camera (how much fat rays fatten the polygons): by the first
  // frame's, once, as a single render from it would.
  if (build.accel == AccelKind::automatic) {
    const CameraSwap first(scene_, path_.front());
    build.accel = choose_accel(scene_, hints_for(make_camera(scene_, s.options), s)).kind;
  }
  // Embree's ray scene sizes its float slack by the farthest point rays start from, the
  // eye included (accel/embree/embree_ray_scene.cpp): built for the path's farthest eye,
  // it holds for every frame.
  size_t farthest = 0;
  for (size_t i = 1; i < path_.size(); ++i)
    if (max_abs(path_[i].from) > max_abs(path_[farthest].from)) farthest = i;
  {
    const CameraSwap at_farthest(scene_, path_[farthest]);
    PreparedRender prepared = prepare_render(scene_, build, max_memory, true, false);
    accel_ = std::move(prepared.accel);
    build_s_ = prepared.build_s;
  }
}

RenderResult FrameRenderer::render(size_t i) {
  if (i >= path_.size())
    throw UsageError("frame " + std::to_string(i) + " of a path of " + std::to_string(path_.size()) + " frames");
  const CameraSwap frame(scene_, path_[i]);
  const RenderOptions& o = settings_.options;
  const Camera camera = make_camera(scene_, o);
  Stopwatch aim_clock;
  const bool aimed = accel_->aim_primary_cones(hints_for(camera, settings_));
  last_aim_s_ = aimed ? aim_clock.seconds() : 0;
  aims_ += aimed;
  const RenderSetup setup(scene_, *accel_, camera, o);
  return ct::render(setup, nullptr);
}

}  // namespace ct::api
