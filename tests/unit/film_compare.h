// Comparing two films in the render tests.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "core/film.h"

namespace ct::test {

// Mean |a - b| over the pixels and R, G, B.
inline double mean_rgb_error(const Film& a, const Film& b) {
  double sum = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x)
      for (int c : {kR, kG, kB}) sum += std::fabs(a.pixel(x, y)[c] - b.pixel(x, y)[c]);
  return sum / (3.0 * a.width() * a.height());
}

// Whether two films hold the same bits in every channel (EXPECT_TRUE(same_bits(a, b))).
inline ::testing::AssertionResult same_bits(const Film& a, const Film& b) {
  if (a.data().size() != b.data().size())
    return ::testing::AssertionFailure() << "films of " << a.data().size() << " and " << b.data().size() << " floats";
  if (std::memcmp(a.data().data(), b.data().data(), a.data().size() * sizeof(float)) != 0)
    return ::testing::AssertionFailure() << "the films' bits differ";
  return ::testing::AssertionSuccess();
}

}  // namespace ct::test
