// Rendering a scene built in code, as the CLI does: its camera, an accelerator of `kind`
// culling for that camera, then every pixel (the render tests).
#pragma once

#include <memory>

#include "accel/accel.h"
#include "shading/integrator.h"

namespace ct::test {

inline RenderResult render_scene(const Scene& scene, const RenderOptions& o, AccelKind kind = AccelKind::automatic) {
  const Camera camera = make_camera(scene, o);
  const CullingHints hints{camera.eye(), camera.tan_spread(), false};
  const std::unique_ptr<Accel> accel = make_accel(kind, scene, hints);
  return render_pixels({scene, *accel, o}, nullptr);
}

}  // namespace ct::test
