// A batch's frames: one scene rendered from a path of cameras with one accelerator, built
// once for the whole path. Only what depends on the camera is remade between frames (the
// fat rays' prisms, aimed at each frame's eye: Accel::aim_primary_cones), so that a frame
// equals, pixel for pixel and counter for counter, a single render from its camera.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "core/scene.h"
#include "shading/render_result.h"
#include "tools/render_api/render_job.h"
#include "tools/render_api/render_settings.h"

namespace ct::api {

class FrameRenderer {
 public:
  // `path`: every frame's camera (each a copy of the scene's with its from, at, up and
  // fov changed; the resolution is the settings' or the scene's). `s` is resolved. The
  // checks of a single render (resolution, ray budget, memory) are made here, before any
  // frame; throws UsageError for an empty path or a camera that cannot look (from == at,
  // up along the view, coordinates beyond the loaders' range).
  FrameRenderer(Scene& scene, const RenderSettings& s, uint64_t max_memory, std::vector<CameraSpec> path);

  size_t frames() const { return path_.size(); }
  // Renders frame `i` (0 <= i < frames()). The scene's camera is that frame's during the
  // render and its own again after. Not to be called from two threads at once.
  RenderResult render(size_t i);

  const Accel& accel() const { return *accel_; }
  double build_s() const { return build_s_; }  // the accelerator's one build
  // Seconds spent re-aiming the accelerator at frame i's camera (0 when nothing was remade).
  double last_aim_s() const { return last_aim_s_; }
  int aims() const { return aims_; }  // frames whose camera remade a part of the accelerator

 private:
  Scene& scene_;
  RenderSettings settings_;
  std::vector<CameraSpec> path_;
  std::unique_ptr<Accel> accel_;
  double build_s_ = 0, last_aim_s_ = 0;
  int aims_ = 0;
};

}  // namespace ct::api
