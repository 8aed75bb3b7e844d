// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_HPSS_SURFACE_3_H
#define CGAL_HPSS_SURFACE_3_H

#include <CGAL/NLPSS/internal/Local_PSS_base.h>

namespace CGAL {

/*!
\ingroup PkgNLPSSLocalModels
\brief Hermite point set surface (Alexa and Adamson 2009): q is projected onto every
sample's tangent plane and the projections are averaged with singular weights
phi_i = (1 - d_i^2/r^2)^4 / d_i^4, together with the normals; the primitive is the plane
through that average with the averaged normal. The singular weights make the surface
interpolate the samples and their normals (Hermite data); between samples it is smooth.
It does not smooth noise by design.

Model of the concept `LocalPointSetSurface_3`.
\tparam GeomTraits a model of `Kernel` (only `FT`, `Point_3` and `Vector_3` are used).
*/
template <class GeomTraits>
class HPSS_surface_3 : public NLPSS::internal::Local_PSS_base<HPSS_surface_3<GeomTraits>, GeomTraits>
{
  using Base = NLPSS::internal::Local_PSS_base<HPSS_surface_3<GeomTraits>, GeomTraits>;
  friend Base;
  using Vector3 = NLPSS::Vector3;
  using Neighborhood = NLPSS::internal::Neighborhood;
  using Algebraic_sphere = NLPSS::internal::Algebraic_sphere;

public:
  /// The surface at scale `t` over shared samples.
  HPSS_surface_3(std::shared_ptr<const PSS_sample_set_3> samples, NLPSS::Length t)
    : Base(std::move(samples), t) {}

  /// The surface at scale `t` over `points` (named parameters as for `PSS_sample_set_3`).
  template <class PointRange, class NamedParameters = parameters::Default_named_parameters>
  HPSS_surface_3(const PointRange& points, NLPSS::Length t,
               const NamedParameters& np = parameters::default_values())
    : Base(std::make_shared<const PSS_sample_set_3>(points, np), t) {}

private:
  Algebraic_sphere fit(const Vector3& q, const Neighborhood& nb, unsigned& flags) const
  {
    double W = 0; Vector3 c = Vector3::Zero(), n = Vector3::Zero();
    for (std::size_t i = 0; i < nb.y.size(); ++i) {
      const Vector3& ni = nb.n[i];
      if (nb.d2[i] < 1e-24)  // q is on a sample: its tangent plane is the primitive
        return Algebraic_sphere::plane(q, nb.radius, nb.y[i], ni);
      const double phi = NLPSS::internal::pss_weight(nb.d2[i]) * nb.m[i] / (nb.d2[i] * nb.d2[i]);
      W += phi; c += phi * nb.y[i].dot(ni) * ni; n += phi * ni;
    }
    if (!(W > 0) || n.norm() < 1e-6 * W) return this->fallback_plane(q, nb, flags);
    return Algebraic_sphere::plane(q, nb.radius, c / W, n.normalized());
  }
};

} // namespace CGAL

#endif
