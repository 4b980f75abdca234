// One render from its settings, for the CLI and the Python package alike: the checks made
// before any expensive work (resolution, memory, ray budget), the scene's load options, and
// the camera and accelerator a render needs beside its scene.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "accel/accel.h"
#include "core/camera.h"
#include "core/scene.h"
#include "tools/render_api/render_settings.h"

namespace ct::api {

// "WIDTHxHEIGHT" (--res). Throws UsageError for a malformed or out-of-range value.
void parse_resolution(const std::string& s, int* w, int* h);

// --max-memory's value in bytes ("" = the default). Throws UsageError for a malformed size.
uint64_t max_memory_bytes(const std::string& value);

// The scene's load options: --cylinder-segments, the -D definitions (UsageError for one
// without '='), the memory limit.
SceneLoadOptions load_options(const RenderSettings& s, uint64_t max_memory);

// What a render needs beside its scene, checked against the limits and built.
struct PreparedRender {
  Camera camera;
  std::unique_ptr<Accel> accel;
  double build_s = 0;
};

// Makes the camera (the scene's resolution refused when too large), checks ray mode's ray
// budget (--max-rays) and the render's memory estimate (the film only when `film_needed`;
// its PNG encoding when `png`), then builds the accelerator. `s` is resolved.
PreparedRender prepare_render(const Scene& scene, const RenderSettings& s, uint64_t max_memory, bool film_needed,
                              bool png);

}  // namespace ct::api
