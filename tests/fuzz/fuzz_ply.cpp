// Fuzzes the PLY mesh loader (core/scene_io/mesh/mesh_*.cpp, CGAL's reader): any input either loads
// into a scene that keeps every invariant the renderer relies on, or fails with a SceneError.
#include "core/scene.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = ct::fuzz::write_input(data, size, "ply");
  ct::fuzz::only_scene_errors([&] { ct::fuzz::check_loaded_scene(ct::load_scene(path)); });
  return 0;
}
