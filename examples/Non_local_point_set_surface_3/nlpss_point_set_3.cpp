// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// A scan in a CGAL::Point_set_3: read from PLY with its normals and its other per-point
// properties, cleaned of outliers (eq. 13), filtered with the non-local point set surface
// (eq. 10) and written back to PLY with every property kept.
//   nlpss_point_set_3 [input.ply [output.ply]]
// Without an input, a built-in noisy scan (a sphere with 1% outliers and the properties
// "intensity" and "scan") is written to nlpss_point_set_3_input.ply first and read from there.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Point_set_3.h>
#include <CGAL/Point_set_3/IO.h>
#include <CGAL/nlpss_point_set_processing.h>

#include <cmath>
#include <iostream>
#include <random>
#include <string>

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Vector = Kernel::Vector_3;
using Point_set = CGAL::Point_set_3<Point, Vector>;
using Concurrency_tag = CGAL::Parallel_if_available_tag;

// 5000 samples of the unit sphere with Gaussian noise (sigma 0.005), radial normals, an
// "intensity" (float) and the index of the "scan" (int) each sample came from; 1% outliers.
bool write_builtin_scan(const std::string& path)
{
  Point_set scan(true);
  auto intensity = scan.add_property_map<float>("intensity", 0.f).first;
  auto scan_id = scan.add_property_map<int>("scan", 0).first;
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0, 0.005);
  const int n = 5000;
  for (int i = 0; i < n; ++i) {
    const double z = 1 - 2 * (i + 0.5) / n, r = std::sqrt(1 - z * z), a = 2.399963 * i;
    const Vector d(r * std::cos(a), r * std::sin(a), z);
    const double offset = i % 100 == 0 ? 0.15 : noise(rng);  // every 100th sample an outlier
    const auto it = scan.insert(CGAL::ORIGIN + (1 + offset) * d, d);
    intensity[*it] = float(0.5 + 0.5 * d.z());
    scan_id[*it] = d.x() > 0 ? 0 : 1;
  }
  return CGAL::IO::write_point_set(path, scan, CGAL::parameters::stream_precision(17));
}

int main(int argc, char** argv)
{
  const std::string input = argc > 1 ? argv[1] : "nlpss_point_set_3_input.ply";
  const std::string output = argc > 2 ? argv[2] : "nlpss_point_set_3_output.ply";
  if (argc < 2 && !write_builtin_scan(input)) {
    std::cerr << "cannot write " << input << "\n";
    return 1;
  }

  Point_set points;
  if (!CGAL::IO::read_point_set(input, points)) {
    std::cerr << "cannot read " << input << "\n";
    return 1;
  }
  // NLPSS needs oriented normals: read from nx, ny, nz (otherwise estimate them with
  // CGAL::jet_estimate_normals and orient them with CGAL::mst_orient_normals first).
  if (!points.has_normal_map()) {
    std::cerr << input << " has no normals\n";
    return 1;
  }
  std::cout << "read " << points.size() << " points with properties:";
  for (const std::string& p : points.properties()) std::cout << " " << p;
  std::cout << "\n";

  CGAL::NLPSS::Parameters prm;  // t0 = 22 s, t1 from the noise, 5x5 patches, automatic h
  try {
    // 1. Outliers: the samples farthest from the NLPSS (at most 2%, only those farther than
    // 4 times the estimated noise) are moved to the end of the range; remove() marks them
    // removed, collect_garbage() erases them with their properties.
    {
      const CGAL::Non_local_point_set_surface_3<Kernel> nlpss(points, prm, points.parameters());
      const double fmax = 4 * nlpss.estimated_sample_noise();
      const auto first_removed = CGAL::nlpss_remove_outliers<Concurrency_tag>(
          points, nlpss, points.parameters().threshold_percent(2).threshold_distance(fmax));
      points.remove(first_removed, points.end());
      std::cout << "removed " << points.number_of_removed_points() << " outliers (|f| > " << fmax << ")\n";
      points.collect_garbage();
    }

    // 2. Filtering with the NLPSS of the remaining points: positions and normals are replaced,
    // every other property stays with its point.
    const CGAL::NLPSS::Point_set_processing_result done =
        CGAL::nlpss_smooth_point_set<Concurrency_tag>(points, prm, points.parameters());
    if (!done) return 1;
    std::cout << "filtered: " << done.moved << " points moved, " << done.held_back() << " held back\n";
  } catch (const std::exception& e) {  // Invalid_point_set, Invalid_parameter
    std::cerr << e.what() << "\n";
    return 1;
  }

  // PLY (binary by default) with the normals and every other property.
  if (!CGAL::IO::write_point_set(output, points, CGAL::parameters::stream_precision(17))) {
    std::cerr << "cannot write " << output << "\n";
    return 1;
  }
  std::cout << "wrote " << points.size() << " points to " << output << "\n";
  return 0;
}
