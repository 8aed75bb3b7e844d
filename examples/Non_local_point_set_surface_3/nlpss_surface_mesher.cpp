// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The design card's user: the non-local point set surface as an ImplicitFunction for CGAL's
// Surface_mesher (make_surface_mesh), exactly as for Poisson_reconstruction_function.
//   nlpss_surface_mesher [input.xyz (points with oriented normals)] [output.off]
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Non_local_point_set_surface_3.h>
#include <CGAL/Point_set_surface_implicit_function_3.h>
#include <CGAL/Surface_mesh_default_triangulation_3.h>
#include <CGAL/Surface_mesh_complex_2_in_triangulation_3.h>
#include <CGAL/Surface_mesh_default_criteria_3.h>
#include <CGAL/Implicit_surface_3.h>
#include <CGAL/make_surface_mesh.h>
#include <CGAL/IO/facets_in_complex_2_to_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/IO/read_points.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>

#include <cmath>
#include <functional>
#include <iostream>
#include <vector>

using K = CGAL::Epick;
using Point = K::Point_3;
using Pwn = std::pair<Point, K::Vector_3>;
using NLPSS = CGAL::Non_local_point_set_surface_3<K>;
using Function = CGAL::Point_set_surface_implicit_function_3<NLPSS>;
using Tr = CGAL::Surface_mesh_default_triangulation_3;
using C2T3 = CGAL::Surface_mesh_complex_2_in_triangulation_3<Tr>;

int main(int argc, char** argv)
{
  std::vector<Pwn> points;
  const auto np = CGAL::parameters::point_map(CGAL::First_of_pair_property_map<Pwn>())
                      .normal_map(CGAL::Second_of_pair_property_map<Pwn>());
  if (argc > 1 && !CGAL::IO::read_points(argv[1], std::back_inserter(points), np)) {
    std::cerr << "cannot read " << argv[1] << "\n";
    return 1;
  }
  if (argc <= 1)  // a rippled sphere (Fibonacci lattice, radial normals)
    for (int i = 0, n = 2000; i < n; ++i) {
      const double z = 1 - 2 * (i + 0.5) / n, r = std::sqrt(1 - z * z), a = 2.399963 * i;
      const K::Vector_3 d(r * std::cos(a), r * std::sin(a), z);
      points.emplace_back(CGAL::ORIGIN + (1 + 0.02 * std::sin(8 * a) * r) * d, d);
    }

  try {
    const NLPSS surface(points, CGAL::NLPSS::Parameters(), np);  // throws on bad input
    const Function f(surface);  // copies share the surface: cheap, thread safe
    const double s = surface.samples().average_spacing();

    // As with Poisson: a bounding sphere centred at a point where f < 0.
    const Point inner = f.get_inner_point();
    const K::Sphere_3 bs = f.bounding_sphere();
    const double R = std::sqrt(CGAL::squared_distance(inner, bs.center())) + std::sqrt(bs.squared_radius());
    CGAL::Implicit_surface_3<K, std::function<K::FT(Point)>> implicit_surface(f, K::Sphere_3(inner, R * R),
                                                                               0.01 * s / R);
    const CGAL::Surface_mesh_default_criteria_3<Tr> criteria(25., 3 * s, 0.2 * s);  // angle, radius, distance

    Tr tr;
    C2T3 c2t3(tr);
    CGAL::make_surface_mesh(c2t3, implicit_surface, criteria, CGAL::Manifold_with_boundary_tag());
    CGAL::Surface_mesh<Point> mesh;
    CGAL::facets_in_complex_2_to_triangle_mesh(c2t3, mesh);
    std::cout << mesh.number_of_vertices() << " vertices, " << mesh.number_of_faces() << " faces, "
              << f.number_of_evaluations() << " evaluations of f_NL\n";
    CGAL::IO::write_polygon_mesh(argc > 2 ? argv[2] : "nlpss_surface_mesher.off", mesh,
                                 CGAL::parameters::stream_precision(17));
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
