// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_RIMLS_SURFACE_3_H
#define CGAL_RIMLS_SURFACE_3_H

#include <CGAL/NLPSS/internal/Local_PSS_base.h>

namespace CGAL {

/*!
\ingroup PkgNLPSSLocalModels
\brief Robust implicit moving least squares surface (Oztireli, Guennebaud and Gross
2009): IMLS with weights iteratively reweighted by the normal residual
exp(-|n_i - grad f|^2 / sigma_n^2), sigma_n = 0.75, three refits, as MeshLab's reference
implementation (which, like this one, omits the residual term sigma_r). The primitive at q
is the plane f(q) + grad f(q).(x - q) = 0.

Model of the concept `LocalPointSetSurface_3`.
\tparam GeomTraits a model of `Kernel` (only `FT`, `Point_3` and `Vector_3` are used).
*/
template <class GeomTraits>
class RIMLS_surface_3 : public NLPSS::internal::Local_PSS_base<RIMLS_surface_3<GeomTraits>, GeomTraits>
{
  using Base = NLPSS::internal::Local_PSS_base<RIMLS_surface_3<GeomTraits>, GeomTraits>;
  friend Base;
  using Vector3 = NLPSS::Vector3;
  using Neighborhood = NLPSS::internal::Neighborhood;
  using Algebraic_sphere = NLPSS::internal::Algebraic_sphere;

public:
  /// The surface at scale `t` over shared samples.
  RIMLS_surface_3(std::shared_ptr<const PSS_sample_set_3> samples, NLPSS::Length t)
    : Base(std::move(samples), t) {}

  /// The surface at scale `t` over `points` (named parameters as for `PSS_sample_set_3`).
  template <class PointRange, class NamedParameters = parameters::Default_named_parameters>
  RIMLS_surface_3(const PointRange& points, NLPSS::Length t,
               const NamedParameters& np = parameters::default_values())
    : Base(std::make_shared<const PSS_sample_set_3>(points, np), t) {}

private:
  Algebraic_sphere fit(const Vector3& q, const Neighborhood& nb, unsigned& flags) const
  {
    const double sigma_n2 = 0.75 * 0.75;
    double f = 0; Vector3 grad = Vector3::Zero();
    for (int refit = 0; refit <= 3; ++refit) {
      double sW = 0, sF = 0; Vector3 sGw = Vector3::Zero(), sGF = Vector3::Zero(), sN = Vector3::Zero();
      for (std::size_t i = 0; i < nb.y.size(); ++i) {
        const Vector3 px = -nb.y[i];                 // (q - p_i) / r
        const Vector3& ni = nb.n[i];
        const double fx = px.dot(ni);
        double alpha = 1;
        if (refit > 0) alpha = std::exp(-(ni - grad).squaredNorm() / sigma_n2);
        const double a = 1 - nb.d2[i];
        if (a <= 0) continue;
        const double phi = a * a * a * a * nb.m[i];
        const Vector3 dphi = -8 * a * a * a * nb.m[i] * px;  // gradient of m (1 - |px|^2)^4
        const double w = alpha * phi;
        const Vector3 gw = alpha * dphi;
        sW += w; sGw += gw; sF += w * fx; sGF += gw * fx; sN += w * ni;
      }
      if (!(sW > 1e-300)) return this->fallback_plane(q, nb, flags);
      const double fn = sF / sW;
      grad = (sGF - fn * sGw + sN) / sW;
      const bool done = refit > 0 && std::abs(fn - f) < 1e-9;
      f = fn;
      if (done) break;
    }
    Algebraic_sphere s;
    s.center = q; s.scale = nb.radius; s.ul = grad; s.u0 = f; s.u4 = 0;
    if (!s.normalize()) return this->fallback_plane(q, nb, flags);
    return s;
  }
};

} // namespace CGAL

#endif
