// Rendering a scene built in code, as the CLI does: its camera, an accelerator of `kind`
// culling for that camera, then every pixel (the render tests).
#pragma once

#include <memory>
#include <utility>

#include "accel/accel.h"
#include "shading/integrator.h"

namespace ct::test {

inline RenderResult render_scene(const Scene& scene, const RenderOptions& o, AccelKind kind = AccelKind::automatic) {
  const Camera camera = make_camera(scene, o);
  const CullingHints hints{camera.eye(), camera.tan_spread(), false};
  const std::unique_ptr<Accel> accel = make_accel(kind, scene, hints);
  return render_pixels({scene, *accel, o}, nullptr);
}

// The same render on 1 thread in 16-pixel tiles and on 2 threads in 7-pixel tiles (tiles
// that do not divide the image): for the tests that its bits depend on neither.
inline std::pair<RenderResult, RenderResult> render_on_one_and_two_threads(const Scene& scene, const Accel& accel,
                                                                           RenderOptions o) {
  o.threads = 1;
  o.tile_size = 16;
  RenderResult one = render_pixels({scene, accel, o}, nullptr);
  o.threads = 2;
  o.tile_size = 7;
  return {std::move(one), render_pixels({scene, accel, o}, nullptr)};
}

}  // namespace ct::test
