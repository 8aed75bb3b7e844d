// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// `nlpss reconstruct`: meshes the zero set of any surface of the package (NLPSS or a local
// model). The one place of the driver that knows the mesher.
#ifndef NLPSS_CLI_RECONSTRUCT_H
#define NLPSS_CLI_RECONSTRUCT_H

#include "nlpss_cli_io.h"

#include <CGAL/Point_set_surface_implicit_function_3.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Implicit_surface_3.h>
#include <CGAL/make_surface_mesh.h>
#include <CGAL/Surface_mesh_default_triangulation_3.h>
#include <CGAL/Surface_mesh_complex_2_in_triangulation_3.h>
#include <CGAL/Surface_mesh_default_criteria_3.h>
#include <CGAL/IO/facets_in_complex_2_to_triangle_mesh.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>
#include <CGAL/Random.h>

namespace nlpss_cli {

using Mesh = CGAL::Surface_mesh<Point>;

/// Surface_mesher on the package's implicit-function adapter, Poisson-style criteria relative
/// to the average spacing s: angle 25 degrees, radius 2 s, distance 0.375 s.
template <class Surface>
void reconstruct_mesh(const Surface& surface, Mesh& mesh, std::uint64_t seed, Progress& progress)
{
  using F = CGAL::Point_set_surface_implicit_function_3<Surface>;
  using Tr = CGAL::Surface_mesh_default_triangulation_3;
  using C2t3 = CGAL::Surface_mesh_complex_2_in_triangulation_3<Tr>;
  using GT = Tr::Geom_traits;
  CGAL::get_default_random() = CGAL::Random(unsigned(seed));
  const F f(surface);
  const double s = surface.samples().average_spacing();
  const auto bs = f.bounding_sphere();
  const Point inner = f.get_inner_point();
  const double R = std::sqrt(CGAL::squared_distance(inner, bs.center())) + std::sqrt(bs.squared_radius());
  std::size_t calls = 0;
  auto fn = [&](GT::Point_3 p) -> GT::FT {
    if ((++calls & 1023) == 0) {
      check_interrupted();
      progress(0.0);  // keeps the "still working" line alive
    }
    return f.value(CGAL::NLPSS::Vector3(p.x(), p.y(), p.z()));
  };
  Tr tr;
  C2t3 c2t3(tr);
  CGAL::Implicit_surface_3<GT, std::function<GT::FT(GT::Point_3)>> implicit(
      fn, GT::Sphere_3(GT::Point_3(inner.x(), inner.y(), inner.z()), R * R), 0.375 * s / 1000 / R);
  CGAL::Surface_mesh_default_criteria_3<Tr> criteria(25., 2 * s, 0.375 * s);
  CGAL::make_surface_mesh(c2t3, implicit, criteria, CGAL::Manifold_with_boundary_tag());
  if (tr.number_of_vertices() == 0) throw Runtime_error("the mesher found no surface");
  CGAL::facets_in_complex_2_to_triangle_mesh(c2t3, mesh);
  progress(1.0);
}

inline void write_mesh(const std::string& out, const Mesh& mesh, bool ascii)
{
  atomic_write(out, [&](const std::string& tmp) {
    return CGAL::IO::write_polygon_mesh(tmp, mesh, CGAL::parameters::use_binary_mode(!ascii).stream_precision(17));
  });
}

} // namespace nlpss_cli

#endif
