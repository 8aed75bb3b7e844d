// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_APSS_SURFACE_3_H
#define CGAL_APSS_SURFACE_3_H

#include <CGAL/NLPSS/internal/Local_PSS_base.h>

namespace CGAL {

/*!
\ingroup PkgNLPSSLocalModels
\brief Algebraic point set surface (Guennebaud and Gross 2007): the primitive at q is
the algebraic sphere u0 + ul.x + u4 |x|^2 fitted to positions and normals in the weighted
least squares sense, in the closed form of MeshLab's reference implementation:
u4 = 1/2 (sum w p.n - sum w p . sum w n / W) / (sum w |p|^2 - |sum w p|^2 / W),
ul = (sum w n - 2 u4 sum w p) / W, u0 = -(ul . sum w p + u4 sum w |p|^2) / W,
normalized so that |ul|^2 - 4 u0 u4 = 1. Computed in a frame centred at q and scaled by the
support radius; falls back to the SPSS plane when the neighbourhood has no spread.

Model of the concept `LocalPointSetSurface_3`.
\tparam GeomTraits a model of `Kernel` (only `FT`, `Point_3` and `Vector_3` are used).
*/
template <class GeomTraits>
class APSS_surface_3 : public NLPSS::internal::Local_PSS_base<APSS_surface_3<GeomTraits>, GeomTraits>
{
  using Base = NLPSS::internal::Local_PSS_base<APSS_surface_3<GeomTraits>, GeomTraits>;
  friend Base;
  using Vector3 = NLPSS::Vector3;
  using Neighborhood = NLPSS::internal::Neighborhood;
  using Algebraic_sphere = NLPSS::internal::Algebraic_sphere;

public:
  /// The surface at scale `t` over shared samples.
  APSS_surface_3(std::shared_ptr<const PSS_sample_set_3> samples, NLPSS::Length t)
    : Base(std::move(samples), t) {}

  /// The surface at scale `t` over `points` (named parameters as for `PSS_sample_set_3`).
  template <class PointRange, class NamedParameters = parameters::Default_named_parameters>
  APSS_surface_3(const PointRange& points, NLPSS::Length t,
               const NamedParameters& np = parameters::default_values())
    : Base(std::make_shared<const PSS_sample_set_3>(points, np), t) {}

private:
  Algebraic_sphere fit(const Vector3& q, const Neighborhood& nb, unsigned& flags) const
  {
    double W = 0, Spn = 0, Spp = 0; Vector3 Sp = Vector3::Zero(), Sn = Vector3::Zero();
    for (std::size_t i = 0; i < nb.y.size(); ++i) {
      const double w = NLPSS::internal::pss_weight(nb.d2[i]) * nb.m[i];
      const Vector3& y = nb.y[i];
      const Vector3& ni = nb.n[i];
      W += w; Sp += w * y; Sn += w * ni; Spn += w * y.dot(ni); Spp += w * nb.d2[i];
    }
    if (!(W > 0)) return this->fallback_plane(q, nb, flags);
    const double den = Spp - Sp.squaredNorm() / W;
    if (!(den > 1e-10 * W)) return this->fallback_plane(q, nb, flags);
    Algebraic_sphere s;
    s.center = q; s.scale = nb.radius;
    s.u4 = 0.5 * (Spn - Sp.dot(Sn) / W) / den;
    s.ul = (Sn - 2 * s.u4 * Sp) / W;
    s.u0 = -(s.ul.dot(Sp) + s.u4 * Spp) / W;
    if (!s.normalize()) return this->fallback_plane(q, nb, flags);
    // A sphere of radius below 1e-6 r is a numerical accident, not a surface.
    if (std::abs(s.u4) > 1e6) return this->fallback_plane(q, nb, flags);
    return s;
  }
};

} // namespace CGAL

#endif
