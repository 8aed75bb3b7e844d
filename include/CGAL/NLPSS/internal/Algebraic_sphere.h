// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_NLPSS_INTERNAL_ALGEBRAIC_SPHERE_H
#define CGAL_NLPSS_INTERNAL_ALGEBRAIC_SPHERE_H

#include <CGAL/PSS_sample_set_3.h>
#include <cmath>
#include <limits>

namespace CGAL {
namespace NLPSS {
namespace internal {

// The local primitive of every model: s(y) = u0 + ul.y + u4 |y|^2 in a frame centred at
// `center` and scaled by `scale` (y = (x - center) / scale), which keeps the fit well
// conditioned for any coordinate magnitude. Planes are the case u4 = 0. After normalize(),
// |ul|^2 - 4 u0 u4 = 1 (Pratt), so that s is a first-order signed distance.
struct Algebraic_sphere
{
  Vector3 center = Vector3::Zero();
  double scale = 1;
  double u0 = 0, u4 = 0;
  Vector3 ul = Vector3::UnitZ();

  static Algebraic_sphere plane(const Vector3& center, double scale, const Vector3& point_local,
                                const Vector3& unit_normal)
  {
    Algebraic_sphere s;
    s.center = center;
    s.scale = scale;
    s.ul = unit_normal;
    s.u0 = -unit_normal.dot(point_local);
    s.u4 = 0;
    return s;
  }

  // The sphere through `point` with unit normal `unit_normal` there and the curvature u4 (in
  // the units of `scale`) of another primitive: the Hermite primitive of a point and its
  // normal, bent like the surface it came from. Normalized by construction (u0 = 0, |ul| = 1).
  static Algebraic_sphere tangent_at(const Vector3& point, const Vector3& unit_normal, double u4, double scale)
  {
    Algebraic_sphere s;
    s.center = point;
    s.scale = scale;
    s.ul = unit_normal;
    s.u4 = u4;
    return s;
  }

  // No primitive: NaN distance and normal everywhere.
  static Algebraic_sphere undefined()
  {
    Algebraic_sphere s;
    s.u0 = std::numeric_limits<double>::quiet_NaN();
    s.ul = Vector3::Constant(s.u0);
    return s;
  }

  // Returns false if the primitive is degenerate (imaginary sphere or zero gradient).
  bool normalize()
  {
    const double n2 = ul.squaredNorm() - 4 * u0 * u4;
    if (!(n2 > 1e-24) || !std::isfinite(n2)) return false;
    const double inv = 1 / std::sqrt(n2);
    u0 *= inv; ul *= inv; u4 *= inv;
    return true;
  }

  bool is_plane() const { return u4 == 0; }

  // Signed Euclidean distance to the sphere, exact for both spheres and planes: solving
  // u4 d^2 + d - s = 0 in its stable form avoids the cancellation of |y - c| - R for large R.
  double distance(const Vector3& x) const
  {
    const Vector3 y = (x - center) / scale;
    const double s = u0 + ul.dot(y) + u4 * y.squaredNorm();
    const double disc = (std::max)(0.0, 1 + 4 * u4 * s);
    return scale * 2 * s / (1 + std::sqrt(disc));
  }

  // Unit gradient direction at x (the sphere's radial direction, or the plane normal).
  Vector3 normal(const Vector3& x) const
  {
    const Vector3 y = (x - center) / scale;
    Vector3 g = ul + 2 * u4 * y;
    const double n = g.norm();
    if (!(n > 1e-300)) return ul.normalized();
    return g / n;
  }

  // Orthogonal projection of x onto the primitive.
  Vector3 project(const Vector3& x) const { return x - distance(x) * normal(x); }

  // The signed position s of the intersection x + s d (d a unit vector) nearest to x; where
  // the line misses the sphere, the point of the line closest to it (a continuous choice).
  double offset_along(const Vector3& x, const Vector3& d) const
  {
    const Vector3 y = (x - center) / scale;
    // s(y + u d) = a u^2 + b u + c in scaled units u = s / scale.
    const double a = u4, b = ul.dot(d) + 2 * u4 * y.dot(d), c = u0 + ul.dot(y) + u4 * y.squaredNorm();
    const double disc = b * b - 4 * a * c;
    double u;
    if (disc < 0) u = -b / (2 * a);
    else {
      // The root of smaller magnitude, in the form without cancellation: 2c / (-b -+ sqrt).
      const double q = -0.5 * (b + (b >= 0 ? 1 : -1) * std::sqrt(disc));
      u = q != 0 ? c / q : 0.0;
    }
    return scale * u;
  }
};

} // namespace internal
} // namespace NLPSS
} // namespace CGAL

#endif
