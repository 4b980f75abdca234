// Images are bit-identical for any thread count and tile size: every pixel depends only on
// its own coordinates.
#include <gtest/gtest.h>

#include "accel/accel.h"
#include "shading/integrator.h"
#include "tests/unit/film_compare.h"
#include "tests/unit/render_scene.h"
#include "tests/unit/scene_builders.h"

namespace ct {
namespace {

TEST(RenderDeterminism, AnyThreadCountGivesTheSameBits) {
  Scene s = test::empty_scene(40, 10, 30);
  for (int i = 0; i < 12; ++i) test::add_sphere(s, {-2.0 + 0.37 * i, std::sin(i) * 1.5, -0.2 * i}, 0.2 + 0.05 * i);
  test::add_triangle_grid(s, 4, 2.5, [](double x, double y) { return -3 + 0.1 * x * y; });
  s.finalize();
  const std::unique_ptr<Accel> accel = make_brute_force_accel(s);
  for (RenderMode mode : {RenderMode::cone, RenderMode::ray}) {
    RenderOptions o;
    o.mode = mode;
    o.spp = mode == RenderMode::ray ? 9 : 1;
    const auto [one, two] = test::render_on_one_and_two_threads(s, *accel, o);
    EXPECT_TRUE(test::same_bits(one.film, two.film));
    EXPECT_EQ(one.counters.total().inout_tests, two.counters.total().inout_tests);
    EXPECT_EQ(one.counters.shadow_rays, two.counters.shadow_rays);
  }
}

}  // namespace
}  // namespace ct
