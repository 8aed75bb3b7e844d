// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_NLPSS_INTERNAL_HEIGHT_FIELD_NORMAL_H
#define CGAL_NLPSS_INTERNAL_HEIGHT_FIELD_NORMAL_H

// The normal of the surface through a set of points, at one of them: the slope of a quadratic
// height field h(u, v) fitted by weighted least squares over the points within r, in the frame
// of a first guess n0 of the normal. NLPSS gives its result points this normal: eq. (10)
// moves a point along n^t0, the normal of the smooth base, which ignores the relief the
// displacements put back (measured at 50k samples, sigma 0.5 %: mean error 8.7 degrees on the
// dimpled sphere and 30 on the ridged torus with n^t0, 4.4 and 18.9 with this fit at r = t1,
// against 6.4 and 22.3 for the best APSS by RMS).

#include <CGAL/NLPSS/internal/Fixed_radius_grid.h>
#include <CGAL/NLPSS/internal/Local_PSS_base.h>

#include <Eigen/Cholesky>

#include <cmath>

namespace CGAL {
namespace NLPSS {
namespace internal {

// The slope (gu, gv) of the first K terms of the fit (K = 6: quadratic, 3: plane); false if
// the points do not determine them.
template <int K>
bool height_field_slope(const Eigen::Matrix<double, 6, 6>& M, const Eigen::Matrix<double, 6, 1>& y, double r,
                        double& gu, double& gv)
{
  const Eigen::Matrix<double, K, K> A = M.template topLeftCorner<K, K>().template selfadjointView<Eigen::Lower>();
  const Eigen::LDLT<Eigen::Matrix<double, K, K>> ldlt(A);
  if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-9)) return false;
  const Eigen::Matrix<double, K, 1> x = ldlt.solve(y.template head<K>());
  if (!x.allFinite()) return false;
  gu = x(1) / r;
  gv = x(2) / r;
  return true;
}

// An orthonormal frame (a, b) of the plane orthogonal to the unit vector n, with n = a x b.
inline void tangent_frame(const Vector3& n, Vector3& a, Vector3& b)
{
  a = (std::abs(n.x()) < 0.9 ? Vector3::UnitX() : Vector3::UnitY()).cross(n).normalized();
  b = n.cross(a);
}

// The normal at c of the points of `grid` within its radius r, oriented like n0 (a unit
// vector); n0 itself where fewer than 12 points carry weight or they do not determine a
// quadratic (collinear points), and the slope of a plane (6 points or more) in between. The
// weights are the models' kernel (1 - d^2 / r^2)^4; c itself may be one of the points.
inline Vector3 height_field_normal(const Fixed_radius_grid& grid, const Vector3& c, const Vector3& n0)
{
  if (!c.allFinite() || !n0.allFinite()) return n0;
  const double r = grid.radius(), r2 = r * r;
  Vector3 a, b;
  tangent_frame(n0, a, b);
  // Normal equations of h = x0 + x1 u + x2 v + x3 u^2 + x4 uv + x5 v^2, (u, v) in units of r.
  Eigen::Matrix<double, 6, 6> M = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> y = Eigen::Matrix<double, 6, 1>::Zero();
  int count = 0;
  grid.for_each_entry_within(c, [&](std::uint32_t e) {
    const Vector3 d = grid.position(e) - c;
    const double w = pss_weight(d.squaredNorm() / r2);
    if (!(w > 0)) return;
    const double u = d.dot(a) / r, v = d.dot(b) / r;
    Eigen::Matrix<double, 6, 1> phi;
    phi << 1, u, v, u * u, u * v, v * v;
    M.selfadjointView<Eigen::Lower>().rankUpdate(phi, w);
    y += (w * d.dot(n0)) * phi;
    ++count;
  });
  double gu = 0, gv = 0;
  if (!(count >= 12 && height_field_slope<6>(M, y, r, gu, gv)) && !(count >= 6 && height_field_slope<3>(M, y, r, gu, gv)))
    return n0;
  return (n0 - gu * a - gv * b).normalized();
}

} // namespace internal
} // namespace NLPSS
} // namespace CGAL

#endif
