// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The Poisson pipeline: filter a noisy scan with NLPSS (positions and normals), then mesh it
// with CGAL's poisson_surface_reconstruction_delaunay, as a CGAL user meshes clean points.
// Meshing the NLPSS implicit function itself: nlpss_surface_reconstruction.cpp.
//   nlpss_poisson_reconstruction [input.ply|.xyz (points with oriented normals)] [output.off]
// Without an input: a noisy unit sphere, meshed both from the raw and from the filtered
// points at the same criteria, with the RMS distance of each mesh's faces to the true sphere.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/nlpss_point_set_processing.h>
#include <CGAL/poisson_surface_reconstruction.h>
#include <CGAL/compute_average_spacing.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/IO/read_points.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>

#include <cmath>
#include <iostream>
#include <random>
#include <utility>
#include <vector>

using K = CGAL::Epick;
using Point = K::Point_3;
using Pwn = std::pair<Point, K::Vector_3>;
using Mesh = CGAL::Surface_mesh<Point>;
using Concurrency = CGAL::Parallel_if_available_tag;

const CGAL::First_of_pair_property_map<Pwn> point_map;
const CGAL::Second_of_pair_property_map<Pwn> normal_map;

// CGAL's Poisson reconstruction as in its example (the spacing over 6 neighbours, its angle and
// radius criteria), with a facet distance of 0.15 spacings (instead of 0.375: filtered points are smooth, and at CGAL's default their mesh is
// coarse, its faces 2.5 times as far from the true sphere below as at 0.15). Its initial
// points come from CGAL's default random generator, seeded here: the mesh is reproducible.
bool poisson(const std::vector<Pwn>& points, Mesh& mesh)
{
  const double spacing = CGAL::compute_average_spacing<Concurrency>(points, 6, CGAL::parameters::point_map(point_map));
  CGAL::get_default_random() = CGAL::Random(0);
  return CGAL::poisson_surface_reconstruction_delaunay(points.begin(), points.end(), point_map, normal_map, mesh, spacing,
                                                       20.0, 30.0, 0.15);
}

// Over 20 random points on every face (the faces' chords count, not only their vertices).
double rms_to_unit_sphere(const Mesh& mesh)
{
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(0, 1);
  double s = 0;
  std::size_t n = 0;
  for (const auto f : mesh.faces()) {
    const auto h = mesh.halfedge(f);
    const Point a = mesh.point(mesh.source(h)), b = mesh.point(mesh.target(h)), c = mesh.point(mesh.target(mesh.next(h)));
    for (int k = 0; k < 20; ++k, ++n) {
      double x = u(rng), y = u(rng);
      if (x + y > 1) { x = 1 - x; y = 1 - y; }
      const K::Vector_3 p = (a - CGAL::ORIGIN) + x * (b - a) + y * (c - a);
      s += std::pow(std::sqrt(p.squared_length()) - 1, 2);
    }
  }
  return std::sqrt(s / double(n));
}

int main(int argc, char** argv)
{
  std::vector<Pwn> points;
  const bool builtin = argc < 2;
  if (!builtin) {
    if (!CGAL::IO::read_points(argv[1], std::back_inserter(points), CGAL::parameters::point_map(point_map).normal_map(normal_map))) {
      std::cerr << "cannot read " << argv[1] << "\n";
      return 1;
    }
  } else {  // 20 000 samples of the unit sphere, Gaussian noise of 0.005 along the true normals
    std::mt19937 rng(1);
    std::normal_distribution<double> g(0, 1), noise(0, 0.005);
    while (points.size() < 20000) {
      const K::Vector_3 d(g(rng), g(rng), g(rng));
      const double len = std::sqrt(d.squared_length());
      if (!(len > 1e-9)) continue;
      points.emplace_back(CGAL::ORIGIN + (1 + noise(rng)) * (d / len), d / len);
    }
  }

  // Filtering with the defaults: every sample projected onto the NLPSS, its normal the result
  // surface's. The raw points are kept for the comparison below.
  std::vector<Pwn> filtered = points;
  const CGAL::NLPSS::Point_set_processing_result done = CGAL::nlpss_smooth_point_set<Concurrency>(
      filtered, CGAL::NLPSS::Parameters(), CGAL::parameters::point_map(point_map).normal_map(normal_map));
  if (!done) { std::cerr << "filtering was cancelled\n"; return 1; }

  Mesh mesh;
  if (!poisson(filtered, mesh)) { std::cerr << "Poisson reconstruction failed\n"; return 1; }
  std::cout << "NLPSS + Poisson: " << mesh.number_of_vertices() << " vertices, " << mesh.number_of_faces() << " faces\n";
  if (builtin) {
    Mesh raw;
    if (!poisson(points, raw)) { std::cerr << "Poisson reconstruction failed\n"; return 1; }
    std::cout << "RMS distance of the faces to the true sphere: " << rms_to_unit_sphere(raw) << " (Poisson on the raw points), "
              << rms_to_unit_sphere(mesh) << " (Poisson on the NLPSS-filtered points)\n";
  }
  CGAL::IO::write_polygon_mesh(argc > 2 ? argv[2] : "nlpss_poisson.off", mesh, CGAL::parameters::stream_precision(17));
  return 0;
}
