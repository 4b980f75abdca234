// Comparing two films in the render tests.
#pragma once

#include <cmath>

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

}  // namespace ct::test
