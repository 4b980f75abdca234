// Fuzzes the path from a scene file to pixels: load (NFF, or JSON when the input starts with
// '{'), finalize, build every accelerator, render a 4x4 image in cone mode with each and in
// ray mode with brute force. Every image must be finite with alpha in [0, 1], and the
// accelerators must agree with brute force bit for bit (they are conservative culling only).
#include <cctype>
#include <cstring>
#include <memory>

#include "accel/accel.h"
#include "shading/integrator.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

void check_film(const ct::Film& film, const char* what) {
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) {
      const float* p = film.pixel(x, y);
      for (int c : {ct::kR, ct::kG, ct::kB, ct::kA, ct::kDepth})
        CT_FUZZ_CHECK(std::isfinite(p[c]), std::string(what) + ": channel " + film.channel_names()[c]);
      CT_FUZZ_CHECK(p[ct::kA] >= 0 && p[ct::kA] <= 1, std::string(what) + ": alpha");
    }
}

bool same_pixels(const ct::Film& a, const ct::Film& b) {
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x)
      if (std::memcmp(a.pixel(x, y), b.pixel(x, y), (ct::kDepth + 1) * sizeof(float)) != 0) return false;
  return true;
}

void render_everywhere(const ct::Scene& scene) {
  ct::RenderOptions o;
  o.width = o.height = 4;
  o.threads = 1;
  const ct::Camera camera = ct::make_camera(scene, o);
  const ct::CullingHints hints{camera.eye(), camera.tan_spread(), false};

  const std::unique_ptr<ct::Accel> brute = ct::make_brute_force_accel(scene);
  const ct::RenderResult reference = ct::render_pixels({scene, *brute, o}, nullptr);
  check_film(reference.film, "brute force");
  for (ct::AccelKind kind : {ct::AccelKind::embree_box, ct::AccelKind::embree_fatray}) {
    const std::unique_ptr<ct::Accel> accel = ct::make_embree_accel(kind, scene, hints);
    const ct::RenderResult r = ct::render_pixels({scene, *accel, o}, nullptr);
    check_film(r.film, ct::name_of(kind));
    CT_FUZZ_CHECK(same_pixels(r.film, reference.film), std::string(ct::name_of(kind)) + " differs from brute force");
  }
  o.mode = ct::RenderMode::ray;
  o.spp = 4;
  check_film(ct::render_pixels({scene, *brute, o}, nullptr).film, "ray mode");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  size_t first = 0;
  while (first < size && std::isspace(data[first])) ++first;
  const bool json = first < size && data[first] == '{';
  const std::string path = ct::fuzz::write_input(data, size, json ? "json" : "nff");
  ct::fuzz::only_scene_errors([&] {
    const ct::Scene scene = ct::load_scene(path);
    ct::fuzz::check_loaded_scene(scene);
    render_everywhere(scene);
  });
  return 0;
}
