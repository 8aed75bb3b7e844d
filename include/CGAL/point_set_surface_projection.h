// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_POINT_SET_SURFACE_PROJECTION_H
#define CGAL_POINT_SET_SURFACE_PROJECTION_H

#include <CGAL/NLPSS/internal/parallel_for.h>
#include <CGAL/PSS_sample_set_3.h>
#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <vector>

namespace CGAL {

/*!
\ingroup PkgNLPSSAlgorithms
\brief Projects every point of `points` onto `surface` and replaces its position (and its
normal, if a `normal_map` is given) by the projection and the surface normal there.

Works with every model of `LocalPointSetSurface_3` and with
`Non_local_point_set_surface_3` (filtering, paper section IV.D), so that methods are compared
like with like. The number and order of the points are kept.

\tparam ConcurrencyTag `CGAL::Sequential_tag` or `CGAL::Parallel_tag`.
\param points the points to project (often the samples `surface` was built from).
\param surface the surface, whose `project(const NLPSS::Vector3&)` returns a `PSS_projection`.
\param np named parameters: `point_map`, `normal_map` (optional), `callback` (progress in
[0, 1]; returning false cancels, and then `points` are left unchanged).
\return false if cancelled.
*/
template <class ConcurrencyTag, class PointRange, class Surface,
          class NamedParameters = parameters::Default_named_parameters>
bool project_onto_point_set_surface(PointRange& points, const Surface& surface,
                                    const NamedParameters& np = parameters::default_values())
{
  using NP_helper = Point_set_processing_3_np_helper<PointRange, NamedParameters>;
  using Point = typename boost::property_traits<typename NP_helper::Point_map>::value_type;
  using Vector = typename NP_helper::Geom_traits::Vector_3;
  auto point_map = NP_helper::get_point_map(points, np);
  auto normal_map = NP_helper::get_normal_map(points, np);
  const std::function<bool(double)> callback =
      parameters::choose_parameter(parameters::get_parameter(np, internal_np::callback), std::function<bool(double)>());

  std::vector<typename PointRange::iterator> items;
  for (auto it = points.begin(); it != points.end(); ++it) items.push_back(it);
  std::vector<NLPSS::Vector3> pos(items.size()), nor(items.size());
  for (std::size_t i = 0; i < items.size(); ++i) {
    const auto& p = get(point_map, *items[i]);
    pos[i] = NLPSS::Vector3(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
  }
  const bool done = NLPSS::internal::parallel_for<ConcurrencyTag>(
      items.size(),
      [&](std::size_t i) {
        const auto r = surface.project(pos[i]);
        pos[i] = r.point;
        nor[i] = r.normal;
      },
      callback);
  if (!done) return false;
  for (std::size_t i = 0; i < items.size(); ++i) {
    put(point_map, *items[i], Point(pos[i].x(), pos[i].y(), pos[i].z()));
    if constexpr (NP_helper::has_normal_map())
      put(normal_map, *items[i], Vector(nor[i].x(), nor[i].y(), nor[i].z()));
  }
  return true;
}

} // namespace CGAL

#endif
