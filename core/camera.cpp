#include "core/camera.h"

#include <algorithm>
#include <cmath>

namespace ct {

double footprint_radius_in_pixels(Footprint f) {
  switch (f) {
    case Footprint::paper: return 1.0;
    case Footprint::equal_area: return 1.0 / std::sqrt(M_PI);
    case Footprint::half_pixel: return 0.5;
  }
  return 1.0;
}

Camera::Camera(const CameraSpec& cam, int width, int height, Footprint footprint)
    : width_(width > 0 ? width : cam.width), height_(height > 0 ? height : cam.height) {
  eye_ = cam.from;
  forward_ = normalize(cam.at - cam.from);
  // NFF allows an up vector that is not perpendicular to the view: Gram-Schmidt it.
  right_ = normalize(cross(forward_, cam.up));
  up_ = cross(right_, forward_);
  const int n = std::max(width_, height_);
  const double span = 2.0 * std::tan(cam.fov_deg * M_PI / 360.0);
  const bool centres = cam.fov_convention == FovConvention::pixel_centers && n > 1;
  pixel_width_ = span / (centres ? n - 1 : n);
  tan_spread_ = pixel_width_ * footprint_radius_in_pixels(footprint);
  hither_ = cam.hither;
}

Vec3 Camera::direction(double px, double py) const {
  const double sx = (px - 0.5 * (width_ - 1)) * pixel_width_;
  const double sy = (0.5 * (height_ - 1) - py) * pixel_width_;
  return normalize(forward_ + right_ * sx + up_ * sy);
}

Cone Camera::primary_cone(int x, int y) const {
  Cone c;
  c.origin = eye_;
  c.dir = direction(x, y);
  c.tan_spread = tan_spread_;
  c.virtual_offset = 0;
  // The hither plane is perpendicular to the view direction.
  c.t_min = hither_ / dot(c.dir, forward_);
  return c;
}

Cone Camera::block_cone(int x0, int y0, int x1, int y1) const {
  // Axis through the block's centre; spread = the widest angle from it to any corner
  // pixel's axis plus that pixel cone's own spread (corners are the extremes because the
  // set of screen points within a given angle of the axis is convex, an ellipse, so the
  // widest angle over the rectangle is reached at a corner).
  Cone c;
  c.origin = eye_;
  c.dir = direction(0.5 * (x0 + x1 - 1), 0.5 * (y0 + y1 - 1));
  const double pixel_a = std::atan(tan_spread_);
  double a = 0;
  const int xs[2] = {x0, x1 - 1}, ys[2] = {y0, y1 - 1};
  for (int ix = 0; ix < 2; ++ix)
    for (int iy = 0; iy < 2; ++iy) {
      const Vec3 d = direction(xs[ix], ys[iy]);
      const double ang = std::atan2(length(cross(c.dir, d)), dot(c.dir, d));
      a = std::max(a, ang);
    }
  // A sliver of margin keeps the enclosure conservative against rounding.
  c.tan_spread = std::tan(std::min(a + pixel_a, 1.5)) * (1 + 1e-12) + 1e-300;
  c.t_min = 0;  // blocks start at the eye: their lists must hold whatever a pixel sees
  return c;
}

double Camera::min_hither_distance(int x0, int y0, int x1, int y1) const {
  // t_min = hither / cos(angle to the view direction): smallest at the pixel nearest the
  // image centre.
  const double cx = std::clamp(0.5 * (width_ - 1), double(x0), double(x1 - 1));
  const double cy = std::clamp(0.5 * (height_ - 1), double(y0), double(y1 - 1));
  return hither_ / dot(direction(cx, cy), forward_);
}

}  // namespace ct
