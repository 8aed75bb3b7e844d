// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Compiled against the installed headers by ../test_install.cmake: filters noisy samples of the
// unit sphere with the NLPSS and fails unless they get much closer to it.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/nlpss_point_set_processing.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <utility>
#include <vector>

using K = CGAL::Epick;
using Pwn = std::pair<K::Point_3, K::Vector_3>;

double rms_distance_to_unit_sphere(const std::vector<Pwn>& points)
{
  double s = 0;
  for (const Pwn& p : points) {
    const double d = std::sqrt((p.first - CGAL::ORIGIN).squared_length()) - 1;
    s += d * d;
  }
  return std::sqrt(s / double(points.size()));
}

int main()
{
  // 2000 samples of the unit sphere (Fibonacci lattice), radial noise of sigma 0.01, exact normals.
  std::vector<Pwn> points;
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 0.01);
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    const double z = 1 - 2 * (i + 0.5) / n, r = std::sqrt(1 - z * z), a = 2.399963 * i;
    const K::Vector_3 d(r * std::cos(a), r * std::sin(a), z);
    points.emplace_back(CGAL::ORIGIN + (1 + noise(rng)) * d, d);
  }
  const auto np = CGAL::parameters::point_map(CGAL::First_of_pair_property_map<Pwn>())
                      .normal_map(CGAL::Second_of_pair_property_map<Pwn>());
  const double before = rms_distance_to_unit_sphere(points);
  const CGAL::NLPSS::Point_set_processing_result done =
      CGAL::nlpss_smooth_point_set<CGAL::Parallel_if_available_tag>(points, CGAL::NLPSS::Parameters(), np);
  const double after = rms_distance_to_unit_sphere(points);
  std::printf("installed NLPSS: %zu of %d samples moved, RMS distance to the sphere %.5f -> %.5f\n", done.moved, n,
              before, after);
  return done && after < 0.5 * before ? 0 : 1;
}
