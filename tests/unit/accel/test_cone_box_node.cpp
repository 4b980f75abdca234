// The cone BVH's four-lane node test (cone_box_node.h) gives the scalar cone_may_touch_box's
// answer for every child, and the BVH's traversal with it visits the same primitives in the
// same order as with the scalar test: random cones (spreads 1e-9 to 1.4 rad, any depth range,
// axes along the coordinate axes, apexes inside boxes) against random boxes and real scenes.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "accel/cone_box.h"
#include "accel/cone_box_node.h"
#include "accel/embree/cone_bvh.h"
#include "core/scene.h"

namespace ct {
namespace {

// Restores the widest test when a test ends.
struct WidestLanesAfter {
  ~WidestLanesAfter() { use_cone_box_lanes(widest_cone_box_lanes()); }
};

double log_uniform(std::mt19937_64& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(std::log(lo), std::log(hi));
  return std::exp(u(rng));
}

// A unit axis: random, or (one time in four) along a coordinate axis or in a coordinate
// plane, so that the slab test's zero-direction branch runs.
Vec3 random_axis(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  Vec3 d{g(rng), g(rng), g(rng)};
  switch (rng() % 8) {
    case 0: {
      const int a = static_cast<int>(rng() % 3);
      const double s = rng() % 2 ? 1.0 : -1.0;
      d = Vec3{a == 0 ? s : 0.0, a == 1 ? s : 0.0, a == 2 ? s : 0.0};
      break;
    }
    case 1: d = Vec3{0, d.y, d.z}; break;
    case 2: d = Vec3{d.x, 0, d.z}; break;
    default: break;
  }
  return normalize(d);
}

ConeFrame random_cone(std::mt19937_64& rng, const Vec3& apex, double scene_size) {
  Cone c;
  c.origin = apex;
  c.dir = random_axis(rng);
  c.tan_spread = std::tan(log_uniform(rng, 1e-9, 1.4));
  ConeFrame f = ConeFrame::from(c);
  // Depth ranges: the whole cone, from the apex on, one slice, or one behind the apex.
  std::uniform_real_distribution<double> u(0, 1);
  switch (rng() % 4) {
    case 0: break;
    case 1: f.z_near = 0, f.z_far = scene_size * u(rng); break;
    case 2: f.z_near = scene_size * u(rng), f.z_far = f.z_near + scene_size * u(rng); break;
    default: f.z_near = -scene_size * u(rng), f.z_far = f.z_near + 2 * scene_size * u(rng); break;
  }
  return f;
}

// Four boxes in double, as a leaf's primitives have them, and in float rounded outwards,
// as a BVH node has them.
struct Boxes {
  Vec3 lo[4], hi[4];
  float node_lo[3][4], node_hi[3][4];
};

float round_out(double x, double direction) {
  const float f = static_cast<float>(x);
  return (direction < 0 ? f > x : f < x) ? std::nextafter(f, static_cast<float>(direction)) : f;
}

// Four boxes about `centre`, each a few orders of magnitude in size, some flat, some
// containing `centre` (the apex, for the cones that start inside a box).
Boxes random_boxes(std::mt19937_64& rng, const Vec3& centre, double scale) {
  std::uniform_real_distribution<double> u(-1, 1);
  Boxes b;
  for (int i = 0; i < 4; ++i) {
    const bool around = rng() % 4 == 0;
    double lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      const double size = rng() % 6 == 0 ? 0.0 : scale * log_uniform(rng, 1e-6, 1.0);
      const double c = centre[a] + (around ? 0.5 * size * u(rng) : scale * u(rng));
      lo[a] = c - 0.5 * size, hi[a] = c + 0.5 * size;
      b.node_lo[a][i] = round_out(lo[a], -INFINITY);
      b.node_hi[a][i] = round_out(hi[a], INFINITY);
    }
    b.lo[i] = {lo[0], lo[1], lo[2]}, b.hi[i] = {hi[0], hi[1], hi[2]};
  }
  return b;
}

// What cone_may_touch_box says of each node box, and of each double box.
unsigned node_bits(const ConeFrame& cone, const Boxes& b) {
  unsigned bits = 0;
  for (int i = 0; i < 4; ++i)
    if (cone_may_touch_box(cone, {b.node_lo[0][i], b.node_lo[1][i], b.node_lo[2][i]},
                           {b.node_hi[0][i], b.node_hi[1][i], b.node_hi[2][i]}))
      bits |= 1u << i;
  return bits;
}
unsigned prim_bits(const ConeFrame& cone, const Boxes& b) {
  unsigned bits = 0;
  for (int i = 0; i < 4; ++i)
    if (cone_may_touch_box(cone, b.lo[i], b.hi[i])) bits |= 1u << i;
  return bits;
}

// The tests in use against node_bits and prim_bits; the primitives' test on every count
// from one to four, the boxes taken in reverse order (through the index list).
void expect_lanes_agree(const ConeFrame& cone, const Boxes& b, const std::string& where) {
  const ConeBoxTests tests = cone_box_tests();
  const ConeBoxQuery q = ConeBoxQuery::from(cone);
  ASSERT_EQ(tests.children(q, b.node_lo, b.node_hi), node_bits(cone, b)) << where;
  const unsigned expected = prim_bits(cone, b);
  const uint32_t reversed[4] = {3, 2, 1, 0};
  for (int count = 1; count <= 4; ++count) {
    unsigned want = 0;
    for (int i = 0; i < count; ++i) want |= (expected >> reversed[i] & 1) << i;
    ASSERT_EQ(tests.prims(q, b.lo, b.hi, reversed, count), want) << where << ", " << count << " primitives";
  }
}

TEST(ConeBoxNode, LanesEqualTheScalarTestOnRandomBoxes) {
  const WidestLanesAfter restore;
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<std::pair<ConeFrame, Boxes>> cases;
  int touched = 0, missed = 0;
  for (int k = 0; k < 100000; ++k) {
    const double scale = log_uniform(rng, 1e-3, 1e4);
    const Vec3 apex{scale * u(rng), scale * u(rng), scale * u(rng)};
    const ConeFrame cone = random_cone(rng, apex, 4 * scale);
    // Boxes about the apex, or about a point on the axis ahead of it.
    const Vec3 centre = rng() % 2 ? apex : apex + cone.frame.w * (2 * scale * (u(rng) + 1));
    cases.push_back({cone, random_boxes(rng, centre, scale)});
    const int hits = std::popcount(node_bits(cone, cases.back().second));
    touched += hits, missed += 4 - hits;
  }
  // Both answers, often: the comparison means something.
  EXPECT_GT(touched, 50000);
  EXPECT_GT(missed, 50000);
  for (int lanes : {1, 4}) {
    if (!use_cone_box_lanes(lanes)) continue;  // no AVX2 on this CPU
    for (size_t k = 0; k < cases.size(); ++k) {
      expect_lanes_agree(cases[k].first, cases[k].second,
                         std::to_string(lanes) + " lanes, case " + std::to_string(k));
      if (HasFatalFailure()) return;
    }
  }
}

// Where the scalar test's answer flips: a cone parameter (the apex's position along a line,
// the spread, the near or the far depth) bisected down to two neighbouring doubles that
// give a child different answers. There one of the test's conditions holds by a rounding
// error or less, so lanes that rounded differently from the scalar test would disagree.
TEST(ConeBoxNode, LanesEqualTheScalarTestWhereItsAnswerFlips) {
  const WidestLanesAfter restore;
  if (!use_cone_box_lanes(4)) GTEST_SKIP() << "no AVX2 on this CPU: the scalar test is the only one";

  std::mt19937_64 rng(1515);
  std::uniform_real_distribution<double> u(-1, 1);
  std::normal_distribution<double> g;
  int flips[4] = {0, 0, 0, 0};
  for (int k = 0; k < 20000; ++k) {
    const double scale = log_uniform(rng, 1e-3, 1e4);
    const Vec3 apex{scale * u(rng), scale * u(rng), scale * u(rng)};
    const ConeFrame base = random_cone(rng, apex, 4 * scale);
    const Boxes b = random_boxes(rng, apex + base.frame.w * (2 * scale * (u(rng) + 1)), scale);
    const int what = k % 4;
    const bool of_node = k / 4 % 2;  // bisect the float (node) or the double box's answer
    const int child = static_cast<int>(rng() % 4);
    // From the apex to near the child's centre (s = 1), and as far the other way.
    const Vec3 centre = (b.lo[child] + b.hi[child]) * 0.5;
    const Vec3 line = centre - apex + Vec3{g(rng), g(rng), g(rng)} * (0.01 * scale);
    auto cone_at = [&](double s) {
      ConeFrame c = base;
      if (what == 0) c.apex = base.apex + line * s;
      if (what == 1) c.tan_a = s;
      if (what == 2) c.z_near = s;
      if (what == 3) c.z_far = s;
      return c;
    };
    // A range of the parameter over which the answer may flip.
    double lo = -1, hi = 1;  // the apex along `line`
    if (what == 1) lo = 0, hi = 2;
    if (what == 2) lo = -8 * scale, hi = std::fmin(base.z_far, 8 * scale);
    if (what == 3) lo = base.z_near, hi = 8 * scale;
    auto answer = [&](double s) {
      const ConeFrame c = cone_at(s);
      return (of_node ? node_bits(c, b) : prim_bits(c, b)) >> child & 1;
    };
    const unsigned at_lo = answer(lo);
    if (answer(hi) == at_lo) continue;
    for (int step = 0; step < 200; ++step) {
      const double mid = 0.5 * (lo + hi);
      if (mid == lo || mid == hi) break;
      (answer(mid) == at_lo ? lo : hi) = mid;
    }
    for (const double s : {lo, hi}) {
      expect_lanes_agree(cone_at(s), b, std::to_string(k) + ", parameter " + std::to_string(what));
      if (HasFatalFailure()) return;
    }
    ++flips[what];
  }
  for (int what = 0; what < 4; ++what) EXPECT_GT(flips[what], 500) << "parameter " << what;
}

// Every primitive the traversal visits, in order.
std::vector<uint32_t> visits(const ConeBVH& bvh, const ConeFrame& cone) {
  std::vector<uint32_t> out;
  bvh.traverse(cone, [&](uint32_t p) { out.push_back(p); });
  return out;
}

class ConeBoxNodeScene : public testing::TestWithParam<std::string> {};

TEST_P(ConeBoxNodeScene, TraversalVisitsWhatTheScalarTestVisits) {
  const WidestLanesAfter restore;
  if (widest_cone_box_lanes() < 4) GTEST_SKIP() << "no AVX2 on this CPU: the scalar test is the only one";
  const Scene scene = load_scene(std::string(CT_SHARED_DIR) + "/spd/" + GetParam() + ".nff");
  const ConeBVH bvh(scene);
  const Box3 bounds = scene.finite_bounds();
  const double size = length(bounds.hi - bounds.lo);
  std::mt19937_64 rng(151);
  std::uniform_real_distribution<double> u(0, 1);
  uint64_t visited = 0;
  int empty = 0;
  for (int k = 0; k < 4000; ++k) {
    // Apexes in the scene's box (inside primitives' boxes often: shadow cones start on
    // surfaces), half of them at the camera's eye (primary and Warnock block cones).
    Vec3 apex = scene.camera.from;
    if (k % 2) {
      apex = {bounds.lo.x + u(rng) * (bounds.hi.x - bounds.lo.x), bounds.lo.y + u(rng) * (bounds.hi.y - bounds.lo.y),
              bounds.lo.z + u(rng) * (bounds.hi.z - bounds.lo.z)};
    }
    const ConeFrame cone = random_cone(rng, apex, size);
    ASSERT_TRUE(use_cone_box_lanes(1));
    const std::vector<uint32_t> expected = visits(bvh, cone);
    ASSERT_TRUE(use_cone_box_lanes(4));
    ASSERT_EQ(visits(bvh, cone), expected) << k;
    visited += expected.size();
    empty += expected.empty();
  }
  EXPECT_GT(visited, 4000u);
  EXPECT_GT(empty, 40);
}

INSTANTIATE_TEST_SUITE_P(Spd, ConeBoxNodeScene, testing::Values("teapot", "tree"));

}  // namespace
}  // namespace ct
