// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Reconstruction with the non-local point set surface in one call, as
// poisson_surface_reconstruction_delaunay. Meshing the implicit function yourself:
// nlpss_surface_mesher.cpp (Surface_mesher) and nlpss_mesh_3.cpp (parallel Mesh_3).
//   nlpss_surface_reconstruction [input.xyz (points with oriented normals)] [output.off]
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/nlpss_surface_reconstruction_delaunay.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/IO/read_points.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>

#include <cmath>
#include <iostream>
#include <vector>

using K = CGAL::Epick;
using Point = K::Point_3;
using Pwn = std::pair<Point, K::Vector_3>;
using Mesh = CGAL::Surface_mesh<Point>;

int main(int argc, char** argv)
{
  std::vector<Pwn> points;
  const auto pm = CGAL::First_of_pair_property_map<Pwn>();
  const auto nm = CGAL::Second_of_pair_property_map<Pwn>();
  if (argc > 1) {
    if (!CGAL::IO::read_points(argv[1], std::back_inserter(points), CGAL::parameters::point_map(pm).normal_map(nm))) {
      std::cerr << "cannot read " << argv[1] << "\n";
      return 1;
    }
  } else {  // a noisy sphere (Fibonacci lattice, radial normals)
    const int n = 1500;
    for (int i = 0; i < n; ++i) {
      const double z = 1 - 2 * (i + 0.5) / n, r = std::sqrt(1 - z * z), a = 2.399963 * i;
      const double e = 0.01 * std::sin(37.0 * i);  // deterministic "noise"
      const K::Vector_3 d(r * std::cos(a), r * std::sin(a), z);
      points.emplace_back(CGAL::ORIGIN + (1 + e) * d, d);
    }
  }

  // NLPSS (the defaults for meshing: the interpolated evaluation), Surface_mesher, criteria
  // relative to the spacing.
  Mesh mesh;
  CGAL::NLPSS::Reconstruction_report report;
  const bool ok = CGAL::nlpss_surface_reconstruction_delaunay(
      points, mesh,
      CGAL::NLPSS::parameters::facet_radius(3.0).report(&report).point_map(pm).normal_map(nm).callback(
          [](double p) { std::cerr << "\r" << int(100 * p) << "% "; return true; }),
      CGAL::NLPSS::Parameters::for_meshing());
  std::cerr << "\n";
  if (!ok) { std::cerr << "reconstruction failed: " << report.message << "\n"; return 1; }
  std::cout << report.number_of_vertices << " vertices, " << report.number_of_faces << " faces, "
            << (report.closed ? "closed" : "with borders") << "; NLPSS " << report.build_seconds << " s, meshing "
            << report.mesh_seconds << " s (" << report.evaluations << " evaluations)\n";
  CGAL::IO::write_polygon_mesh(argc > 2 ? argv[2] : "nlpss.off", mesh, CGAL::parameters::stream_precision(17));
  return 0;
}
