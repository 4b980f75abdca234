// Pinhole camera and primary cones. One spread for all pixels (the paper): the cone's
// radius at the virtual screen (unit distance) is a fixed multiple of the pixel width.
#pragma once

#include "core/cone.h"
#include "core/enum_names.h"
#include "core/scene.h"

namespace ct {

// Primary cone footprint. The paper's: radius = one pixel width. Equal-area: the disk has
// the pixel's area (radius = width / sqrt(pi)). Half-pixel: the inscribed disk.
enum class Footprint { paper, equal_area, half_pixel };
inline constexpr EnumName<Footprint> kFootprintNames[] = {{Footprint::paper, "paper", "one pixel width"},
                                                          {Footprint::equal_area, "equal-area", "the pixel's area"},
                                                          {Footprint::half_pixel, "half-pixel",
                                                           "the inscribed disk"}};
constexpr std::span<const EnumName<Footprint>> enum_names(Footprint) { return kFootprintNames; }

double footprint_radius_in_pixels(Footprint f);

class Camera {
 public:
  // `width`/`height` override the camera's resolution when > 0.
  Camera(const CameraSpec& cam, int width, int height, Footprint footprint);

  int width() const { return width_; }
  int height() const { return height_; }
  double pixel_width() const { return pixel_width_; }  // at unit distance
  double tan_spread() const { return tan_spread_; }
  const Vec3& eye() const { return eye_; }
  const Vec3& forward() const { return forward_; }

  // Unit direction through continuous pixel coordinates (integers are pixel centres,
  // x to the right, y down).
  Vec3 direction(double px, double py) const;
  Cone primary_cone(int x, int y) const;
  // A cone from the eye through the pixel rectangle [x0, x1) x [y0, y1) that encloses the
  // primary cones of all its pixels (Warnock blocks).
  Cone block_cone(int x0, int y0, int x1, int y1) const;
  // The smallest t_min (hither distance along the axis) of the block's pixel cones.
  double min_hither_distance(int x0, int y0, int x1, int y1) const;

 private:
  int width_, height_;
  Vec3 eye_, forward_, right_, up_;
  double pixel_width_, tan_spread_, hither_;
};

}  // namespace ct
