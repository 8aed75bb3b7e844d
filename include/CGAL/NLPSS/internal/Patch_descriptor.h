// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_NLPSS_INTERNAL_PATCH_DESCRIPTOR_H
#define CGAL_NLPSS_INTERNAL_PATCH_DESCRIPTOR_H

// Eq. (6)-(8) of the paper: the patch descriptor M_x of a point x* of the coarse surface S_t0
// (a (2n+1)^2 grid of side l on its tangent plane, valued by the fine surface S_t1, rotated
// about the normal by eq. (7) or by the structure tensor), and the patch distance of eq. (8).

#include <CGAL/NLPSS/parameters.h>
#include <CGAL/NLPSS/internal/Local_PSS_base.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace CGAL {
namespace NLPSS {
namespace internal {

template <class LocalModel>
class Patch_descriptor
{
public:
  Patch_descriptor(const LocalModel& coarse, const LocalModel& fine, const Parameters& prm, double side)
    : m_coarse(coarse), m_fine(fine), m_n(prm.patch_resolution), m_P((2 * m_n + 1) * (2 * m_n + 1)), m_l(side),
      m_step(side / (2 * m_n)), m_orientation(prm.orientation), m_relative(prm.relative_to_coarse)
  {}

  /// The number of values P = (2n + 1)^2.
  int size() const { return m_P; }
  int resolution() const { return m_n; }
  double side() const { return m_l; }
  /// Whether patches are compared also rotated by 180 degrees (the structure tensor's axis has
  /// no sign): the rotation is the reversal of the row-major grid.
  bool compares_rotations() const { return m_orientation == Orientation::structure_tensor; }

  // The descriptor at base point c with coarse normal nn, written to out[k * stride].
  void compute(const Vector3& c, const Vector3& nn, float* out, std::size_t stride) const
  {
    Algebraic_sphere q0;
    unsigned fl = 0;
    if (m_relative) q0 = m_coarse.primitive(c, fl);
    // One neighbour search for the patch's fine fits: the grid's half-diagonal plus t1 holds
    // every support of t1 centred on the grid (1e-6 more for the rounding of the grid
    // points); supports grown beyond t1 search the kd-tree themselves.
    thread_local Neighbor_pool pool;
    thread_local std::vector<Neighbor> found;
    pool.fill(m_fine.samples(), c, (m_l * std::sqrt(0.5) + m_fine.scale()) * (1 + 1e-6), found);
    Fit_context pooled(m_fine.samples(), pool);
    const Algebraic_sphere* q0p = m_relative ? &q0 : nullptr;
    Vector3 u, v;
    any_frame(nn, u, v);
    double cu = 1, cv = 0;
    if (m_orientation == Orientation::gradient) {
      // eq. (7): Gaussian-weighted gradient of the arbitrarily oriented patch M~.
      thread_local std::vector<float> tilde;
      tilde.resize(m_P);
      sample_grid(c, u, v, q0p, tilde.data(), 1);
      const int n = m_n, w = 2 * n + 1;
      const double s2 = double(n) * n;  // sigma_l = n grid steps (the paper's "3l" read in grid units)
      double gu = 0, gv = 0;
      for (int i = -n; i <= n; ++i)
        for (int j = -n; j <= n; ++j) {
          const double g = std::exp(-(i * i + j * j) / s2);
          gu += i * g * tilde[(i + n) * w + (j + n)];  // axis along the ascending gradient of M~
          gv += j * g * tilde[(i + n) * w + (j + n)];
        }
      cu = gu; cv = gv;
    } else {
      // Structure tensor of the fine normals' tangential parts (minus the gradient of the
      // height field) over the patch, Gaussian weighted: exactly rotation equivariant, as it
      // uses the samples, not a resampling in an arbitrary frame.
      const PSS_sample_set_3& S = m_fine.samples();
      const double R = 0.5 * m_l * std::sqrt(2.0), R2 = R * R;  // inside the pool's ball
      const double inv = 1 / (0.25 * m_l * m_l);
      double txx = 0, txy = 0, tyy = 0, gu = 0, gv = 0;
      for (const auto& q : found) {
        if (!(q.second < R2)) continue;
        const Vector3& ni = S.normal(q.first);
        Vector3 t = ni - ni.dot(nn) * nn;
        if (q0p) t -= q0.normal(S.point(q.first)) - q0.normal(S.point(q.first)).dot(nn) * nn;
        const double g = std::exp(-q.second * inv);
        const double a = -t.dot(u), b = -t.dot(v);  // height gradient
        txx += g * a * a; txy += g * a * b; tyy += g * b * b; gu += g * a; gv += g * b;
      }
      const double phi = 0.5 * std::atan2(2 * txy, txx - tyy);
      cu = std::cos(phi); cv = std::sin(phi);
      if (cu * gu + cv * gv < 0) { cu = -cu; cv = -cv; }
    }
    const double len = std::sqrt(cu * cu + cv * cv);
    if (!(len > 1e-300)) { cu = 1; cv = 0; } else { cu /= len; cv /= len; }
    const Vector3 e1 = cu * u + cv * v, e2 = nn.cross(e1);
    sample_grid(c, e1, e2, q0p, out, stride);  // the rotation-normalised patch M
  }

private:
  // An arbitrary but deterministic tangent frame (u, v) at normal nn.
  static void any_frame(const Vector3& nn, Vector3& u, Vector3& v)
  {
    const Vector3 a = std::abs(nn.x()) < 0.6 ? Vector3::UnitX() : (std::abs(nn.y()) < 0.6 ? Vector3::UnitY() : Vector3::UnitZ());
    u = nn.cross(a).normalized();
    v = nn.cross(u);
  }

  // Patch values on the grid spanned by (u, v) at c (eq. 6), minus the coarse primitive q0
  // fitted at c when the patches are relative to the coarse surface.
  void sample_grid(const Vector3& c, const Vector3& u, const Vector3& v, const Algebraic_sphere* q0, float* out,
                   std::size_t stride) const
  {
    int k = 0;
    for (int i = -m_n; i <= m_n; ++i)
      for (int j = -m_n; j <= m_n; ++j, ++k) {
        const Vector3 x = c + m_step * (i * u + j * v);
        double val = m_fine.evaluate(x).value;  // eq. (6)
        if (q0) val -= q0->distance(x);
        out[std::size_t(k) * stride] = float(val);
      }
  }

  const LocalModel& m_coarse;
  const LocalModel& m_fine;
  int m_n, m_P;
  double m_l, m_step;
  Orientation m_orientation;
  bool m_relative;
};

} // namespace internal
} // namespace NLPSS
} // namespace CGAL

#endif
