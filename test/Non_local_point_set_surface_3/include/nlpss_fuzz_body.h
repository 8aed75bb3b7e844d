// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The body of the libFuzzer target (fuzz/fuzz_read_and_filter.cpp), shared with
// test_reliability so that every input the fuzzer ever crashed on (data/bad_input/fuzz/) is a
// regression test of the core suite, under the sanitizers too.
//
// Input: one byte choosing the reader (0: PLY, 1: XYZ, 2: OFF, modulo 3), then the file's
// bytes. Accepted point sets of at most `max_points` samples are filtered by a small NLPSS;
// every filtered point must be finite and within t0 of its input position, else abort().
#ifndef NLPSS_FUZZ_BODY_H
#define NLPSS_FUZZ_BODY_H

#include <CGAL/Simple_cartesian.h>
#include <CGAL/Non_local_point_set_surface_3.h>
#include <CGAL/nlpss_point_set_processing.h>
#include <CGAL/NLPSS/IO/PLY_header.h>
#include <CGAL/IO/read_ply_points.h>
#include <CGAL/IO/read_xyz_points.h>
#include <CGAL/IO/read_off_points.h>
#include <CGAL/property_map.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace nlpss_fuzz {

using K = CGAL::Simple_cartesian<double>;
using Pwn = std::pair<K::Point_3, K::Vector_3>;

/// What happened to one input (for the regression test).
enum class Outcome { read_failed, too_many_points, invalid_point_set, filtered };

inline void fail(const char* what)
{
  std::fprintf(stderr, "nlpss_fuzz: %s\n", what);
  std::abort();
}

inline Outcome run(const std::uint8_t* data, std::size_t size, std::size_t max_points = 300)
{
  if (size < 1) return Outcome::read_failed;
  const int format = data[0] % 3;
  std::istringstream is(std::string(reinterpret_cast<const char*>(data) + 1, size - 1), std::ios::binary);
  std::vector<Pwn> pts;
  const auto np = CGAL::parameters::point_map(CGAL::First_of_pair_property_map<Pwn>())
                      .normal_map(CGAL::Second_of_pair_property_map<Pwn>());
  bool ok = false;
  {
    std::stringstream sink;  // CGAL's readers print diagnostics on std::cerr
    std::streambuf* old = std::cerr.rdbuf(sink.rdbuf());
    try {
      // CGAL 5.5's PLY reader crashes on some malformed headers (see PLY_header.h).
      if (format == 0) ok = CGAL::NLPSS::IO::check_PLY_header(is) && CGAL::IO::read_PLY(is, std::back_inserter(pts), np);
      else if (format == 1) ok = CGAL::IO::read_XYZ(is, std::back_inserter(pts), np);
      else ok = CGAL::IO::read_OFF(is, std::back_inserter(pts), np);
    } catch (const std::exception&) {
      ok = false;  // a reader that throws on malformed input is a clean rejection
    }
    std::cerr.rdbuf(old);
  }
  if (!ok) return Outcome::read_failed;
  if (pts.size() > max_points) return Outcome::too_many_points;

  std::shared_ptr<const CGAL::PSS_sample_set_3> samples;
  try {
    samples = std::make_shared<const CGAL::PSS_sample_set_3>(pts, np);
  } catch (const CGAL::NLPSS::Invalid_point_set&) {
    return Outcome::invalid_point_set;
  }
  CGAL::NLPSS::Parameters prm;
  prm.t0 = CGAL::NLPSS::Length::spacings(6);
  prm.t1 = CGAL::NLPSS::Length::spacings(2);
  prm.patch_resolution = 1;
  const CGAL::Non_local_point_set_surface_3<K, CGAL::APSS_surface_3<K>, CGAL::Sequential_tag> nl(samples, prm);
  std::vector<Pwn> out = pts;
  if (!CGAL::nlpss_smooth_point_set<CGAL::Sequential_tag>(out, nl, np)) fail("filtering cancelled without a callback");
  for (std::size_t i = 0; i < out.size(); ++i) {
    const CGAL::NLPSS::Vector3 q(out[i].first.x(), out[i].first.y(), out[i].first.z());
    if (!q.allFinite()) fail("a filtered point is not finite");
    if (!((q - samples->point(i)).norm() <= nl.t0())) fail("a sample moved farther than t0");
  }
  for (std::size_t i = 0; i < samples->size(); ++i)
    if (!std::isfinite(nl.value_at_sample(i))) fail("an outlier score is not finite");
  return Outcome::filtered;
}

} // namespace nlpss_fuzz

#endif
