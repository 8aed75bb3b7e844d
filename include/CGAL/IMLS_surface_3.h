// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_IMLS_SURFACE_3_H
#define CGAL_IMLS_SURFACE_3_H

#include <CGAL/NLPSS/internal/Local_PSS_base.h>

namespace CGAL {

/*!
\ingroup PkgNLPSSLocalModels
\brief Implicit moving least squares surface (Kolluri 2005; Shen et al. 2004):
f(x) = sum w_i (x - p_i).n_i / sum w_i, a weighted mean of the samples' tangent-plane
distances; its zero set is projected onto along the normalized gradient estimate
sum w_i n_i / sum w_i.

Model of the concept `LocalPointSetSurface_3`.
\tparam GeomTraits a model of `Kernel` (only `FT`, `Point_3` and `Vector_3` are used).
*/
template <class GeomTraits>
class IMLS_surface_3 : public NLPSS::internal::Local_PSS_base<IMLS_surface_3<GeomTraits>, GeomTraits>
{
  using Base = NLPSS::internal::Local_PSS_base<IMLS_surface_3<GeomTraits>, GeomTraits>;
  friend Base;
  using Vector3 = NLPSS::Vector3;
  using Neighborhood = NLPSS::internal::Neighborhood;
  using Algebraic_sphere = NLPSS::internal::Algebraic_sphere;

public:
  /// The surface at scale `t` over shared samples.
  IMLS_surface_3(std::shared_ptr<const PSS_sample_set_3> samples, NLPSS::Length t)
    : Base(std::move(samples), t) {}

  /// The surface at scale `t` over `points` (named parameters as for `PSS_sample_set_3`).
  template <class PointRange, class NamedParameters = parameters::Default_named_parameters>
  IMLS_surface_3(const PointRange& points, NLPSS::Length t,
               const NamedParameters& np = parameters::default_values())
    : Base(std::make_shared<const PSS_sample_set_3>(points, np), t) {}

private:
  Algebraic_sphere fit(const Vector3& q, const Neighborhood& nb, unsigned& flags) const
  {
    double W = 0, Spn = 0; Vector3 n = Vector3::Zero();
    for (std::size_t i = 0; i < nb.y.size(); ++i) {
      const double w = NLPSS::internal::pss_weight(nb.d2[i]) * nb.m[i];
      const Vector3& ni = nb.n[i];
      W += w; Spn += w * nb.y[i].dot(ni); n += w * ni;
    }
    if (!(W > 0) || n.norm() < 1e-6 * W) return this->fallback_plane(q, nb, flags);
    // f(y) = y.(sum w n)/W - (sum w p.n)/W, normalized by |sum w n|/W.
    Algebraic_sphere s;
    s.center = q; s.scale = nb.radius; s.ul = n / W; s.u0 = -Spn / W; s.u4 = 0;
    if (!s.normalize()) return this->fallback_plane(q, nb, flags);
    return s;
  }
};

} // namespace CGAL

#endif
