// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The Mesh_3 path: the non-local point set surface as the implicit function of a
// Labeled_mesh_domain_3, meshed by make_mesh_3 with the parallel (TBB) triangulation, which
// calls the function from every thread at once (it is thread safe). Surface mesh only.
//   nlpss_mesh_3 [input.xyz (points with oriented normals)] [output.off]
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Non_local_point_set_surface_3.h>
#include <CGAL/Point_set_surface_implicit_function_3.h>
#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/make_mesh_3.h>
#include <CGAL/facets_in_complex_3_to_triangle_mesh.h>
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
using NLPSS = CGAL::Non_local_point_set_surface_3<K>;  // parallel construction if TBB is available
using Domain = CGAL::Labeled_mesh_domain_3<K>;
using Tr = CGAL::Mesh_triangulation_3<Domain, CGAL::Default, CGAL::Parallel_if_available_tag>::type;
using C3T3 = CGAL::Mesh_complex_3_in_triangulation_3<Tr>;
using Criteria = CGAL::Mesh_criteria_3<Tr>;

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
    const CGAL::Point_set_surface_implicit_function_3<NLPSS> f(surface);  // thread safe
    const double s = surface.samples().average_spacing();

    // Mesh_3's error bound is relative to half the diagonal of the bounding object.
    const K::Sphere_3 bs = f.bounding_sphere();
    const Domain domain = Domain::create_implicit_mesh_domain(
        std::function<K::FT(const Point&)>(f), bs,
        CGAL::parameters::relative_error_bound = 0.01 * s / std::sqrt(bs.squared_radius()));
    const Criteria criteria(CGAL::parameters::facet_angle = 25, CGAL::parameters::facet_size = 3 * s,
                            CGAL::parameters::facet_distance = 0.2 * s);  // no cell criteria
    const C3T3 c3t3 = CGAL::make_mesh_3<C3T3>(domain, criteria, CGAL::parameters::no_perturb(),
                                              CGAL::parameters::no_exude(),
                                              CGAL::parameters::manifold_with_boundary());
    CGAL::Surface_mesh<Point> mesh;
    CGAL::facets_in_complex_3_to_triangle_mesh(c3t3, mesh);
    std::cout << mesh.number_of_vertices() << " vertices, " << mesh.number_of_faces() << " faces, "
              << f.number_of_evaluations() << " evaluations of f_NL\n";
    CGAL::IO::write_polygon_mesh(argc > 2 ? argv[2] : "nlpss_mesh_3.off", mesh, CGAL::parameters::stream_precision(17));
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
