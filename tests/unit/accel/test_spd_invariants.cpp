// The published SPD invariant for primary rays (Havran and Sixta, 1999): at 513x513, the
// number of primary rays that hit an object. Ray mode, 1 spp, through Embree.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "accel/accel.h"
#include "shading/integrator.h"

namespace ct {
namespace {

struct Invariant {
  const char* scene;
  uint64_t used_int_prim_ray;  // UsedIntPrimRay, havran_stats_grids.txt
};

class SpdInvariant : public ::testing::TestWithParam<Invariant> {};

TEST_P(SpdInvariant, PrimaryRaysHittingObjects) {
  const Invariant inv = GetParam();
  const Scene scene = load_scene(std::string(CT_SHARED_DIR) + "/spd/" + inv.scene + ".nff");
  RenderOptions o;
  o.mode = RenderMode::ray;
  o.spp = 1;
  o.width = o.height = 513;
  o.shadows = false;
  const Camera cam = make_camera(scene, o);
  const std::unique_ptr<Accel> accel = make_accel(AccelKind::embree_box, scene, {cam.eye(), cam.tan_spread()});
  const RenderResult r = render_pixels({scene, *accel, o}, nullptr);
  EXPECT_EQ(r.counters.primary_rays, 513u * 513u);
  const double rel = (double(r.counters.ray_hits) - double(inv.used_int_prim_ray)) / double(inv.used_int_prim_ray);
  std::printf("%-7s primary rays hitting objects: %llu (published %llu, %+.4f%%)\n", inv.scene,
              static_cast<unsigned long long>(r.counters.ray_hits),
              static_cast<unsigned long long>(inv.used_int_prim_ray), 100 * rel);
  EXPECT_LE(std::fabs(rel), 0.001) << inv.scene;
}

INSTANTIATE_TEST_SUITE_P(Havran, SpdInvariant,
                         ::testing::Values(Invariant{"balls", 263169}, Invariant{"gears", 245332},
                                           Invariant{"mount", 173685}, Invariant{"rings", 263169},
                                           Invariant{"teapot", 161546}, Invariant{"tetra", 49950},
                                           Invariant{"tree", 169907}),
                         [](const auto& info) { return std::string(info.param.scene); });

}  // namespace
}  // namespace ct
