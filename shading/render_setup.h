// What every driver renders from, made once per render: the scene, its accelerator, the
// camera and the options. The drivers and the renderers they make hold references into
// it, so it outlives them.
#pragma once

#include "accel/accel.h"
#include "core/camera.h"
#include "core/scene.h"
#include "shading/render_options.h"

namespace ct {

Camera make_camera(const Scene& scene, const RenderOptions& o);

struct RenderSetup {
  // `camera`: make_camera(scene, options), which the caller may have needed before the
  // accelerator existed (its culling hints).
  RenderSetup(const Scene& scene, const Accel& accel, const Camera& camera, const RenderOptions& options)
      : scene(scene), accel(accel), camera(camera), options(options) {}
  RenderSetup(const Scene& scene, const Accel& accel, const RenderOptions& options)
      : RenderSetup(scene, accel, make_camera(scene, options), options) {}

  const Scene& scene;
  const Accel& accel;
  const Camera camera;
  const RenderOptions options;
};

}  // namespace ct
