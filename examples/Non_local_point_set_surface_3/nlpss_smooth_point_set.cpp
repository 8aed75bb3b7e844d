// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Reads an oriented point set, filters it with the non-local point set surface and writes it.
//   nlpss_smooth_point_set input.ply output.ply
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/read_points.h>
#include <CGAL/IO/write_points.h>
#include <CGAL/nlpss_point_set_processing.h>
#include <CGAL/property_map.h>

#include <iostream>
#include <utility>
#include <vector>

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Vector = Kernel::Vector_3;
using Point_with_normal = std::pair<Point, Vector>;

int main(int argc, char** argv)
{
  if (argc != 3) {
    std::cerr << "usage: " << argv[0] << " input.ply output.ply\n";
    return 2;
  }
  std::vector<Point_with_normal> points;
  const auto np = CGAL::parameters::point_map(CGAL::First_of_pair_property_map<Point_with_normal>())
                      .normal_map(CGAL::Second_of_pair_property_map<Point_with_normal>());
  if (!CGAL::IO::read_points(argv[1], std::back_inserter(points), np)) {
    std::cerr << "cannot read " << argv[1] << "\n";
    return 1;
  }

  CGAL::NLPSS::Parameters prm;                    // t0 = 22 s, t1 from the noise, 5x5 patches, automatic h
  prm.t0 = CGAL::NLPSS::Length::spacings(22);     // s = CGAL::compute_average_spacing(points, 6)
  try {
    const CGAL::NLPSS::Point_set_processing_result done = CGAL::nlpss_smooth_point_set<CGAL::Parallel_if_available_tag>(
        points, prm, np.callback([](double f) { std::cerr << "\r" << int(100 * f) << " %"; return true; }));
    std::cerr << "\n";
    if (!done) return 1;
    // Samples whose result would move them farther than t0 (outliers) stay where they were.
    if (done.held_back() > 0) std::cerr << done.held_back() << " samples held back at their input position\n";
  } catch (const std::exception& e) {  // Invalid_point_set, Invalid_parameter
    std::cerr << e.what() << "\n";
    return 1;
  }
  if (!CGAL::IO::write_points(argv[2], points, np.stream_precision(17))) {
    std::cerr << "cannot write " << argv[2] << "\n";
    return 1;
  }
  return 0;
}
