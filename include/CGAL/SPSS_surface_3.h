// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_SPSS_SURFACE_3_H
#define CGAL_SPSS_SURFACE_3_H

#include <CGAL/NLPSS/internal/Local_PSS_base.h>

namespace CGAL {

/*!
\ingroup PkgNLPSSLocalModels
\brief Simple point set surface (Adamson and Alexa 2003; Amenta and Kil 2004): the
primitive at q is the plane through the weighted centroid c(q) = sum w_i p_i / sum w_i with
normal n(q) = normalize(sum w_i n_i), w_i = (1 - |p_i - q|^2 / r^2)^4.

Model of the concept `LocalPointSetSurface_3`.
\tparam GeomTraits a model of `Kernel` (only `FT`, `Point_3` and `Vector_3` are used).
*/
template <class GeomTraits>
class SPSS_surface_3 : public NLPSS::internal::Local_PSS_base<SPSS_surface_3<GeomTraits>, GeomTraits>
{
  using Base = NLPSS::internal::Local_PSS_base<SPSS_surface_3<GeomTraits>, GeomTraits>;
  friend Base;
  using Vector3 = NLPSS::Vector3;
  using Neighborhood = NLPSS::internal::Neighborhood;
  using Algebraic_sphere = NLPSS::internal::Algebraic_sphere;

public:
  /// The surface at scale `t` over shared samples.
  SPSS_surface_3(std::shared_ptr<const PSS_sample_set_3> samples, NLPSS::Length t)
    : Base(std::move(samples), t) {}

  /// The surface at scale `t` over `points` (named parameters as for `PSS_sample_set_3`).
  template <class PointRange, class NamedParameters = parameters::Default_named_parameters>
  SPSS_surface_3(const PointRange& points, NLPSS::Length t,
               const NamedParameters& np = parameters::default_values())
    : Base(std::make_shared<const PSS_sample_set_3>(points, np), t) {}

private:
  Algebraic_sphere fit(const Vector3& q, const Neighborhood& nb, unsigned& flags) const
  {
    double W = 0; Vector3 c = Vector3::Zero(), n = Vector3::Zero();
    for (std::size_t i = 0; i < nb.y.size(); ++i) {
      const double w = NLPSS::internal::pss_weight(nb.d2[i]) * nb.m[i];
      W += w; c += w * nb.y[i]; n += w * nb.n[i];
    }
    if (!(W > 0) || n.norm() < 1e-6 * W) return this->fallback_plane(q, nb, flags);
    return Algebraic_sphere::plane(q, nb.radius, c / W, n.normalized());
  }
};

} // namespace CGAL

#endif
