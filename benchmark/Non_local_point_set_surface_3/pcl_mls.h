// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// PCL's MovingLeastSquares as a benchmark baseline, behind plain arrays so that PCL's headers
// stay in their own translation unit (pcl_mls.cpp), away from CGAL's.
#ifndef NLPSS_BENCH_PCL_MLS_H
#define NLPSS_BENCH_PCL_MLS_H

#include <array>
#include <vector>

namespace nlpss_bench {

// True when the benchmark was built with PCL (Debian libpcl-dev).
bool pcl_available();

// Projects every point onto the MLS polynomial of the given order fitted to its neighbours
// within radius (PCL's default Gaussian weight exp(-d^2 / radius^2)). Returns x, y, z and the
// polynomial's normal per output point (PCL drops points whose neighbourhood is too small).
// threads <= 0: all hardware threads. Throws std::runtime_error when built without PCL.
std::vector<std::array<double, 6>> pcl_mls_smooth(const std::vector<std::array<double, 3>>& points, double radius,
                                                  int order, int threads);

} // namespace nlpss_bench

#endif
