// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_NLPSS_NAMED_PARAMETERS_H
#define CGAL_NLPSS_NAMED_PARAMETERS_H

// The package's own named parameters. CGAL's list of chainable named parameters is closed, so
// these must start a chain: `NLPSS::parameters::reorient_normals(true).point_map(pm)` compiles,
// `CGAL::parameters::point_map(pm).reorient_normals(true)` does not. Every package parameter
// can follow another one. The reconstruction's parameters are declared in
// <CGAL/nlpss_surface_reconstruction_delaunay.h>.

#include <CGAL/Named_function_parameters.h>

namespace CGAL {

namespace internal_np {
enum nlpss_facet_angle_t { nlpss_facet_angle };
enum nlpss_facet_radius_t { nlpss_facet_radius };
enum nlpss_facet_distance_t { nlpss_facet_distance };
enum nlpss_error_bound_t { nlpss_error_bound };
enum nlpss_trim_factor_t { nlpss_trim_factor };
enum nlpss_data_radius_factor_t { nlpss_data_radius_factor };
enum nlpss_mesher_t { nlpss_mesher };
enum nlpss_topology_t { nlpss_topology };
enum nlpss_report_t { nlpss_report };
enum nlpss_reorient_normals_t { nlpss_reorient_normals };
} // namespace internal_np

namespace NLPSS {
namespace parameters {

/*
  A `Named_function_parameters` that can also chain this package's parameters (see above).
*/
template <class T, class Tag, class Base = CGAL::internal_np::No_property>
struct Named_parameters : CGAL::Named_function_parameters<T, Tag, Base>
{
  using NFP = CGAL::Named_function_parameters<T, Tag, Base>;
  using Self = Named_parameters<T, Tag, Base>;
  Named_parameters(const T& v) : NFP(v) {}
  Named_parameters(const T& v, const Base& b) : NFP(v, b) {}

#define CGAL_NLPSS_CHAINED_NP(NAME)                                                          \
  template <class K>                                                                         \
  Named_parameters<K, CGAL::internal_np::nlpss_##NAME##_t, Self> NAME(const K& k) const      \
  {                                                                                          \
    return Named_parameters<K, CGAL::internal_np::nlpss_##NAME##_t, Self>(k, *this);         \
  }
  CGAL_NLPSS_CHAINED_NP(facet_angle)
  CGAL_NLPSS_CHAINED_NP(facet_radius)
  CGAL_NLPSS_CHAINED_NP(facet_distance)
  CGAL_NLPSS_CHAINED_NP(error_bound)
  CGAL_NLPSS_CHAINED_NP(trim_factor)
  CGAL_NLPSS_CHAINED_NP(data_radius_factor)
  CGAL_NLPSS_CHAINED_NP(mesher)
  CGAL_NLPSS_CHAINED_NP(topology)
  CGAL_NLPSS_CHAINED_NP(report)
  CGAL_NLPSS_CHAINED_NP(reorient_normals)
#undef CGAL_NLPSS_CHAINED_NP
};

/*!
\ingroup PkgNLPSSRef
Whether `PSS_sample_set_3`, built from a point range, and so every function of this package
that takes one, re-orients the given normals (default false). false: normals that are not
consistently oriented throw `NLPSS::Inconsistent_normal_orientation` (see
`PSS_sample_set_3::normal_orientation_disagreement()`). true: the normals are re-oriented with
`CGAL::mst_orient_normals()` (18 neighbours) on the sample set's copy, each connected part
keeping the sign that most of its given normals agree with; the user's normals are not
modified. Example: `NLPSS::parameters::reorient_normals(true).point_map(pm).normal_map(nm)`.
*/
inline Named_parameters<bool, CGAL::internal_np::nlpss_reorient_normals_t> reorient_normals(bool b)
{
  return Named_parameters<bool, CGAL::internal_np::nlpss_reorient_normals_t>(b);
}

} // namespace parameters
} // namespace NLPSS
} // namespace CGAL

#endif // CGAL_NLPSS_NAMED_PARAMETERS_H
