// Culling alone: primary cones per second through each strategy's cone_candidates, and
// the candidates each hands to the in/out test, on the SPD scenes at 513x513 (the cones of
// every pixel in turn; fat rays also as renders send them, 8 neighbouring pixels per
// packet). Separates culling's time from the rest of a render. Each run is one whole
// frame (every pixel once), so that candidates per cone are the frame's and equal across
// strategies; --benchmark_repetitions=N repeats it.
//   ./build/bin/bench_culling                               (SPD scenes from ../shared/spd,
//                                                             or the directory CT_SPD_DIR)
//   ./build/bin/bench_culling [benchmark flags] A.nff B.json (these scenes instead; each
//                                                             named by its file's stem)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "accel/accel.h"
#include "core/camera.h"
#include "core/scene.h"

namespace {

using namespace ct;

constexpr int kRes = 513;

struct Setup {
  Scene scene;
  std::unique_ptr<Camera> camera;
  std::map<AccelKind, std::unique_ptr<Accel>> accels;
};

std::filesystem::path spd_dir() {
  if (const char* d = std::getenv("CT_SPD_DIR")) return d;
  return std::filesystem::path(CT_SOURCE_DIR) / ".." / "shared" / "spd";
}

// A scene by its benchmark name: an SPD scene's, or the stem of a file given on the
// command line (scene_files).
std::map<std::string, std::string>& scene_files() {
  static std::map<std::string, std::string> files;
  return files;
}

Setup& setup(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Setup>> cache;
  auto& s = cache[name];
  if (!s) {
    s = std::make_unique<Setup>();
    const auto file = scene_files().find(name);
    s->scene = load_scene(file != scene_files().end() ? file->second : (spd_dir() / (name + ".nff")).string());
    s->camera = std::make_unique<Camera>(s->scene.camera, kRes, kRes, Footprint::paper);
    const CullingHints hints{s->camera->eye(), s->camera->tan_spread()};
    for (AccelKind k : {AccelKind::embree_box, AccelKind::embree_fatray})
      s->accels[k] = make_accel(k, s->scene, hints);
  }
  return *s;
}

void cull(benchmark::State& state, const std::string& name, AccelKind kind) {
  Setup& s = setup(name);
  const Accel& accel = *s.accels.at(kind);
  uint64_t handed = 0;
  auto count = [&](uint32_t) { ++handed; };
  ConeCounters counters;
  int64_t pixel = 0;
  for (auto _ : state) {
    const int x = static_cast<int>(pixel % kRes), y = static_cast<int>(pixel / kRes % kRes);
    ++pixel;
    const ConeFrame f = ConeFrame::from(s.camera->primary_cone(x, y));
    accel.cone_candidates(f, ConeKind::primary, CandidateSink(count), counters);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["cand/cone"] = static_cast<double>(handed) / static_cast<double>(state.iterations());
  state.counters["ns/cone"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                 benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// The fat rays of 8 neighbouring pixels of a row at a time, as renders cull them
// (Accel::primary_candidates, one rtcOccluded8 packet), over the whole depth; time per cone.
void cull_packets(benchmark::State& state, const std::string& name) {
  Setup& s = setup(name);
  const Accel& accel = *s.accels.at(AccelKind::embree_fatray);
  constexpr int kBatch = Accel::kConeBatch;
  std::vector<uint32_t> lists[kBatch];
  ConeFrame frames[kBatch];
  uint64_t handed = 0, cones = 0;
  int64_t pixel = 0;
  for (auto _ : state) {
    const int y = static_cast<int>(pixel / kRes % kRes), x0 = static_cast<int>(pixel % kRes);
    const int n = std::min(kBatch, kRes - x0);
    for (int i = 0; i < n; ++i) frames[i] = ConeFrame::from(s.camera->primary_cone(x0 + i, y));
    pixel += n;
    if (!accel.primary_candidates(frames, n, lists)) state.SkipWithError("no packets for these cones");
    for (int i = 0; i < n; ++i) handed += lists[i].size();
    cones += n;
  }
  state.SetItemsProcessed(static_cast<int64_t>(cones));
  state.counters["cand/cone"] = static_cast<double>(handed) / static_cast<double>(cones);
  state.counters["ns/cone"] = benchmark::Counter(static_cast<double>(cones),
                                                 benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);  // leaves the arguments that are not its flags
  std::vector<std::string> names;
  for (int i = 1; i < argc; ++i) {
    const std::filesystem::path file(argv[i]);
    if (!std::filesystem::is_regular_file(file)) {
      std::fprintf(stderr, "bench_culling: %s: no such scene file\n", argv[i]);
      return 2;
    }
    names.push_back(file.stem().string());
    scene_files()[names.back()] = file.string();
  }
  if (names.empty()) names = {"balls", "gears", "mount", "rings", "teapot", "tetra", "tree"};
  for (const std::string& name : names) {
    for (AccelKind k : {AccelKind::embree_box, AccelKind::embree_fatray})
      benchmark::RegisterBenchmark((std::string(name) + "/" + name_of(k)).c_str(), [name, k](benchmark::State& st) {
        cull(st, name, k);
      })->Iterations(kRes * kRes);
    benchmark::RegisterBenchmark((std::string(name) + "/embree-fatray-packets").c_str(),
                                 [name](benchmark::State& st) {
      cull_packets(st, name);
    })->Iterations(kRes * ((kRes + Accel::kConeBatch - 1) / Accel::kConeBatch));
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
