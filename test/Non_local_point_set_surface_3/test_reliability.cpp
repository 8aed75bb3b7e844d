// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Reliability tests of the library (ctest label "core", small inputs, also run under ASan and
// UBSan by `scripts/test.sh --sanitize`):
//  - the bad-input catalogue data/bad_input/ read with CGAL::IO::read_points: a clean rejection
//    (the reader fails, or PSS_sample_set_3 throws Invalid_point_set with a clear message) or a
//    correct result (relative tolerances at 1e12 and 1e-12); the table of what each file gets
//    is the user manual, section "Bad Input"
//    (doc/Non_local_point_set_surface_3/Non_local_point_set_surface_3.txt);
//  - normals not consistently oriented (half of them flipped, random signs) throw
//    Invalid_point_set with the measured fraction, or are re-oriented on request; oriented
//    inputs with sharp edges (fandisk, facade) are accepted;
//  - no sample moved farther than t0 by filtering (max(1, |beta|) t0 by enhancement), on every
//    test shape with outliers and on the merged bunny range scans;
//  - filtering, enhancement and outlier scores bit-identical across runs and across 1 and 2
//    TBB threads. (Concurrent evaluation of one implicit function object from all TBB threads
//    against sequential evaluation is test_reconstruction's
//    ReconstructionFunction.ConcurrentCallsMatchSequentialApssAndNlpss.)
#include <CGAL/Non_local_point_set_surface_3.h>
#include <CGAL/HPSS_surface_3.h>
#include <CGAL/IMLS_surface_3.h>
#include <CGAL/Point_set_surface_implicit_function_3.h>
#include <CGAL/RIMLS_surface_3.h>
#include <CGAL/SPSS_surface_3.h>
#include <CGAL/nlpss_point_set_processing.h>
#include <CGAL/point_set_surface_projection.h>
#include <CGAL/IO/read_points.h>

#include <gtest/gtest.h>
#include <nlpss_test_shapes.h>
#include <nlpss_fuzz_body.h>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/global_control.h>
#endif

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#ifndef NLPSS_BAD_INPUT_DIR
#define NLPSS_BAD_INPUT_DIR "data/bad_input"
#endif

using namespace nlpss_test;
using CGAL::NLPSS::Length;
using CGAL::NLPSS::Parameters;
using CGAL::NLPSS::Vector3;
using Samples = std::shared_ptr<const CGAL::PSS_sample_set_3>;
using APSS = CGAL::APSS_surface_3<K>;
using NLPSS = CGAL::Non_local_point_set_surface_3<K>;

namespace {

enum class Expect { read_fails, invalid_point_set, valid };

struct Case
{
  const char* file;
  Expect expect;
  const char* message;  // substring of Invalid_point_set::what(), or of nothing
  // valid cases: the true surface, a sphere (centre 0, radius R) or the plane z = z0
  enum Shape { none, sphere, plane } shape = none;
  double size = 0;       // R or z0
  std::size_t count = 0; // expected number of samples read
};

const std::vector<Case>& catalogue()
{
  static const std::vector<Case> c = {
      {"does_not_exist.ply", Expect::read_fails, ""},
      {"empty.ply", Expect::read_fails, ""},  // check_PLY_header: no signature (CGAL alone reads 0 points)
      {"empty.xyz", Expect::invalid_point_set, "0 samples given, at least 8"},
      {"header_only.ply", Expect::invalid_point_set, "0 samples given, at least 8"},
      {"one_point.xyz", Expect::invalid_point_set, "1 samples given, at least 8"},
      {"two_points.xyz", Expect::invalid_point_set, "2 samples given, at least 8"},
      {"three_points.xyz", Expect::invalid_point_set, "3 samples given, at least 8"},
      {"nan.xyz", Expect::read_fails, ""},
      {"inf.xyz", Expect::read_fails, ""},
      {"nan.ply", Expect::invalid_point_set, "sample 50 has a NaN or infinite coordinate"},
      {"inf.ply", Expect::invalid_point_set, "sample 25 has a NaN or infinite coordinate"},
      {"same_point.xyz", Expect::invalid_point_set, "all samples are at one point"},
      {"collinear.xyz", Expect::invalid_point_set, "all samples lie on one line"},
      {"truncated_binary.ply", Expect::read_fails, ""},
      {"lying_header.ply", Expect::read_fails, ""},
      {"random_bytes.ply", Expect::read_fails, ""},
      {"property_before_element.ply", Expect::read_fails, ""},     // found by the fuzzer
      {"element_without_properties.ply", Expect::read_fails, ""},  // found by the fuzzer
      {"vertex_without_xyz.ply", Expect::read_fails, ""},          // CGAL: 10 points at the origin
      {"random_bytes.xyz", Expect::read_fails, ""},
      {"random_bytes.off", Expect::read_fails, ""},
      {"zero_normals.ply", Expect::invalid_point_set, "sample 0 has a zero, NaN or infinite normal"},
      {"flipped_normals.ply", Expect::invalid_point_set, "the normals are not consistently oriented"},
      {"coplanar.ply", Expect::valid, "", Case::plane, 0.5, 400},
      {"partly_duplicated.ply", Expect::valid, "", Case::sphere, 1.0, 450},
      {"lying_header_short.ply", Expect::valid, "", Case::sphere, 1.0, 40},
      {"sphere_1e12.ply", Expect::valid, "", Case::sphere, 1e12, 300},
      {"sphere_1e-12.ply", Expect::valid, "", Case::sphere, 1e-12, 300},
      // found by the fuzzer: 89 samples on a line, one beside it, one 9000 away (only the bound)
      {"near_line_far_outlier.xyz", Expect::valid, "", Case::none, 0, 91},
  };
  return c;
}

// CGAL's readers print diagnostics on std::cerr; keep them out of the test log.
struct Silence_cerr
{
  std::stringstream sink;
  std::streambuf* old;
  Silence_cerr() : old(std::cerr.rdbuf(sink.rdbuf())) {}
  ~Silence_cerr() { std::cerr.rdbuf(old); }
};

bool read(const std::string& path, Point_list& pts)
{
  Silence_cerr quiet;
  if (path.size() > 4 && path.compare(path.size() - 4, 4, ".ply") == 0) {
    std::ifstream is(path, std::ios::binary);
    if (is && !CGAL::NLPSS::IO::check_PLY_header(is)) return false;  // CGAL's reader would crash on some
  }
  try {
    return CGAL::IO::read_points(path, std::back_inserter(pts), np());
  } catch (const std::exception&) {
    return false;
  }
}

// Filtering keeps every point finite and within t0 of its input position; the samples held
// back are exactly those left at their input position, and the counts add up.
void expect_bounded(const NLPSS& nl, const Point_list& input, const Point_list& filtered,
                    const CGAL::NLPSS::Point_set_processing_result& res, const std::string& what)
{
  ASSERT_TRUE(res.completed) << what;
  ASSERT_EQ(res.moved + res.held_back(), input.size()) << what;
  EXPECT_EQ(res.t0, nl.t0()) << what;
  double worst = 0;
  std::size_t unmoved = 0;
  for (std::size_t i = 0; i < input.size(); ++i) {
    const Point_with_normal& p = filtered[i];
    ASSERT_TRUE(std::isfinite(p.first.x()) && std::isfinite(p.first.y()) && std::isfinite(p.first.z())) << what;
    ASSERT_TRUE(std::isfinite(p.second.x()) && std::isfinite(p.second.y()) && std::isfinite(p.second.z())) << what;
    worst = (std::max)(worst, std::sqrt(CGAL::squared_distance(p.first, input[i].first)));
    if (p.first == input[i].first) ++unmoved;
  }
  EXPECT_LE(worst, nl.t0()) << what << ": a sample moved " << worst / nl.t0() << " t0";
  EXPECT_GE(unmoved, res.held_back()) << what;
}

} // namespace

TEST(BadInput, EveryCatalogueFileGetsACleanErrorOrACorrectResult)
{
  for (const Case& c : catalogue()) {
    SCOPED_TRACE(c.file);
    const std::string path = std::string(NLPSS_BAD_INPUT_DIR) + "/" + c.file;
    Point_list pts;
    const bool ok = read(path, pts);
    if (c.expect == Expect::read_fails) {
      EXPECT_FALSE(ok) << "read " << pts.size() << " points";
      continue;
    }
    ASSERT_TRUE(ok);
    if (c.expect == Expect::invalid_point_set) {
      try {
        CGAL::PSS_sample_set_3 s(pts, np());
        ADD_FAILURE() << "accepted " << pts.size() << " samples";
      } catch (const CGAL::NLPSS::Invalid_point_set& e) {
        EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
      }
      continue;
    }
    ASSERT_EQ(pts.size(), c.count);
    const Samples s = std::make_shared<const CGAL::PSS_sample_set_3>(pts, np());
    const double scale = c.shape == Case::sphere ? c.size : s->bbox_diagonal();
    auto error = [&](const Point& p) {
      if (c.shape == Case::none) return 0.0;
      return c.shape == Case::sphere ? std::abs(std::sqrt(CGAL::to_double((p - CGAL::ORIGIN).squared_length())) - c.size) / scale
                                     : std::abs(p.z() - c.size) / scale;
    };
    // The local model and the NLPSS filtering both stay on the true surface (relative error).
    Point_list local = pts;
    CGAL::project_onto_point_set_surface<CGAL::Parallel_tag>(local, APSS(s, Length::spacings(6)), np());
    Point_list filtered = pts;
    const NLPSS nl(s, Parameters());
    const auto res = CGAL::nlpss_smooth_point_set<CGAL::Parallel_tag>(filtered, nl, np());
    expect_bounded(nl, pts, filtered, res, c.file);
    double worst_local = 0, worst_nl = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      worst_local = (std::max)(worst_local, error(local[i].first));
      worst_nl = (std::max)(worst_nl, error(filtered[i].first));
    }
    if (c.shape != Case::none) {
      EXPECT_LT(worst_local, 1e-6) << "APSS";
      EXPECT_LT(worst_nl, 1e-6) << "NLPSS";
    }
    EXPECT_TRUE(std::isfinite(nl.h()) && nl.h() > 0);
  }
}

TEST(BadInput, FilteredPointsMoveAtMostT0OnEveryShapeWithOutliers)
{
  for (const char* name : {"sphere", "dimpled_sphere", "bumpy_sphere", "blob", "torus", "ridged_torus",
                           "studded_plane", "plane"}) {
    SCOPED_TRACE(name);
    const Mesh mesh = make_shape(name);
    const double diag = bbox_diagonal(mesh);
    Point_list pts = sample(mesh, 600, 0.005 * diag, 3);
    // 5% outliers, uniform in the bounding box grown by 20%, with random unit normals.
    CGAL::Bbox_3 b;
    for (const auto& p : pts) b += p.first.bbox();
    Rng rng(17);
    for (int i = 0; i < 30; ++i) {
      auto u = [&](int a) { const double e = 0.2 * (b.max(a) - b.min(a)) + 0.05 * diag; return b.min(a) - e + rng.uniform() * (b.max(a) - b.min(a) + 2 * e); };
      Vector n(rng.gaussian(), rng.gaussian(), rng.gaussian());
      n = n / std::sqrt(n.squared_length());
      pts.emplace_back(Point(u(0), u(1), u(2)), n);
    }
    const Samples s = std::make_shared<const CGAL::PSS_sample_set_3>(pts, np());
    for (double t0 : {6.0, 15.0}) {
      Parameters prm;
      prm.t0 = Length::spacings(t0);
      prm.t1 = Length::spacings(t0 / 5);
      const NLPSS nl(s, prm);
      Point_list filtered = pts;
      const auto res = CGAL::nlpss_smooth_point_set<CGAL::Parallel_tag>(filtered, nl, np());
      expect_bounded(nl, pts, filtered, res, std::string(name) + " t0 = " + std::to_string(t0) + " s");
      // Enhancement: at most max(1, |beta|) t0.
      for (double beta : {-2.0, 0.0, 3.0}) {
        Point_list enhanced = pts;
        ASSERT_TRUE(CGAL::nlpss_enhance_point_set<CGAL::Parallel_tag>(enhanced, nl, beta, np()));
        for (std::size_t i = 0; i < pts.size(); ++i)
          ASSERT_LE(std::sqrt(CGAL::squared_distance(enhanced[i].first, pts[i].first)), (std::max)(1.0, std::abs(beta)) * nl.t0())
              << name << " beta " << beta;
      }
      const std::vector<double> score = CGAL::nlpss_outlier_scores<CGAL::Parallel_tag>(nl);
      for (double x : score) ASSERT_TRUE(std::isfinite(x));
    }
  }
}

// Merged raw range scans (misregistered layers, stray points): a sample whose result lies on
// another layer or far from it is held back, so none moves more than t0 (the driver reports
// the count). Every 8th sample of the 10 scans, 45k samples.
TEST(BadInput, MergedRangeScansMoveAtMostT0)
{
  const Point_list pts = bunny_range_scans(std::string(NLPSS_SHARED_DATA) + "/stanford_bunny/scans", 8);
  if (pts.empty()) GTEST_SKIP() << "the bunny range scans are not in " << NLPSS_SHARED_DATA;
  ASSERT_GT(pts.size(), 40000u);
  const NLPSS nl(std::make_shared<const CGAL::PSS_sample_set_3>(pts, np()), Parameters());
  Point_list filtered = pts;
  const auto res = CGAL::nlpss_smooth_point_set<CGAL::Parallel_tag>(filtered, nl, np());
  std::printf("merged bunny scans: %zu samples, t0 = %.3g, %zu held back (%zu too far, %zu not finite)\n", pts.size(),
              nl.t0(), res.held_back(), res.held_back_far, res.held_back_not_finite);
  expect_bounded(nl, pts, filtered, res, "merged bunny scans");
  EXPECT_LT(res.held_back(), pts.size() / 100);
}

// CGAL 5.5's PLY reader crashes on a property before any element and exhausts memory on an
// element of many items without properties (both found by the fuzzer): check_PLY_header rejects
// them, accepts every PLY of the catalogue that CGAL reads.
TEST(BadInput, PlyHeaderCheckRejectsWhatCrashesCgalsReader)
{
  auto check = [](const std::string& file, std::string* why) {
    std::ifstream is(std::string(NLPSS_BAD_INPUT_DIR) + "/" + file, std::ios::binary);
    return CGAL::NLPSS::IO::check_PLY_header(is, why);
  };
  std::string why;
  EXPECT_FALSE(check("property_before_element.ply", &why));
  EXPECT_NE(why.find("'property' line before any 'element'"), std::string::npos) << why;
  EXPECT_FALSE(check("element_without_properties.ply", &why));
  EXPECT_NE(why.find("an element with 5555555555555 items and no 'property' line"), std::string::npos) << why;
  EXPECT_FALSE(check("vertex_without_xyz.ply", &why));
  EXPECT_NE(why.find("the vertex element has no 'x', 'y' and 'z' properties"), std::string::npos) << why;
  EXPECT_FALSE(check("random_bytes.ply", &why));
  EXPECT_FALSE(check("empty.ply", &why));
  for (const char* f : {"coplanar.ply", "nan.ply", "inf.ply", "header_only.ply", "lying_header.ply", "truncated_binary.ply",
                        "sphere_1e12.ply", "zero_normals.ply"})
    EXPECT_TRUE(check(f, &why)) << f << ": " << why;
  // The stream is put back: CGAL reads the whole file after the check.
  std::ifstream is(std::string(NLPSS_BAD_INPUT_DIR) + "/coplanar.ply", std::ios::binary);
  ASSERT_TRUE(CGAL::NLPSS::IO::check_PLY_header(is));
  Point_list pts;
  EXPECT_TRUE(CGAL::IO::read_PLY(is, std::back_inserter(pts), np()));
  EXPECT_EQ(pts.size(), 400u);
}

namespace {
struct Outputs
{
  std::vector<double> filtered, enhanced, scores;
};

std::vector<double> flatten(const Point_list& p)
{
  std::vector<double> v;
  for (const auto& q : p)
    for (double x : {q.first.x(), q.first.y(), q.first.z(), q.second.x(), q.second.y(), q.second.z()}) v.push_back(x);
  return v;
}

template <class Tag>
Outputs run_once(const Point_list& pts)
{
  using Op = CGAL::Non_local_point_set_surface_3<K, APSS, Tag>;
  const Samples s = std::make_shared<const CGAL::PSS_sample_set_3>(pts, np());
  const Op nl(s, Parameters());
  Outputs r;
  Point_list f = pts, e = pts;
  EXPECT_TRUE(CGAL::nlpss_smooth_point_set<Tag>(f, nl, np()));
  EXPECT_TRUE(CGAL::nlpss_enhance_point_set<Tag>(e, nl, 2.0, np()));
  r.filtered = flatten(f);
  r.enhanced = flatten(e);
  r.scores = CGAL::nlpss_outlier_scores<Tag>(nl);
  return r;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b)
{
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}
} // namespace

TEST(Determinism, FilteringEnhancementAndScoresBitIdenticalAcrossRunsAndThreads)
{
  const Mesh mesh = make_shape("bumpy_sphere");
  const Point_list pts = sample(mesh, 800, 0.005 * bbox_diagonal(mesh), 5);
  const Outputs ref = run_once<CGAL::Sequential_tag>(pts);
  ASSERT_EQ(ref.scores.size(), pts.size());
#ifdef CGAL_LINKED_WITH_TBB
  for (int threads : {1, 2, 1, 2}) {
    SCOPED_TRACE(threads);
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    const Outputs r = run_once<CGAL::Parallel_tag>(pts);
    EXPECT_TRUE(same_bits(ref.filtered, r.filtered));
    EXPECT_TRUE(same_bits(ref.enhanced, r.enhanced));
    EXPECT_TRUE(same_bits(ref.scores, r.scores));
  }
#endif
  const Outputs again = run_once<CGAL::Sequential_tag>(pts);
  EXPECT_TRUE(same_bits(ref.filtered, again.filtered));
  EXPECT_TRUE(same_bits(ref.enhanced, again.enhanced));
  EXPECT_TRUE(same_bits(ref.scores, again.scores));
}

// The fuzzer's body over the whole catalogue (as the fuzzer's seeds: a reader byte, then the
// file) and over every input the fuzzer ever crashed on (data/bad_input/fuzz/, raw fuzzer
// inputs): none may crash (the body aborts on a non-finite or far filtered point).
TEST(BadInput, FuzzerBodyOverCatalogueAndFoundCrashes)
{
  namespace fs = std::filesystem;
  std::size_t runs = 0, filtered = 0;
  auto bytes = [](const fs::path& p) {
    std::ifstream is(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(is)), std::istreambuf_iterator<char>());
  };
  for (const auto& e : fs::directory_iterator(NLPSS_BAD_INPUT_DIR)) {
    const std::string ext = e.path().extension().string();
    const int format = ext == ".ply" ? 0 : ext == ".xyz" ? 1 : ext == ".off" ? 2 : -1;
    if (!e.is_regular_file() || format < 0) continue;
    SCOPED_TRACE(e.path().filename().string());
    const std::string in = char(format) + bytes(e.path());
    const auto o = nlpss_fuzz::run(reinterpret_cast<const std::uint8_t*>(in.data()), in.size(), 500);
    ++runs;
    filtered += o == nlpss_fuzz::Outcome::filtered;
  }
  const fs::path found = fs::path(NLPSS_BAD_INPUT_DIR) / "fuzz";
  if (fs::exists(found))
    for (const auto& e : fs::directory_iterator(found)) {
      if (!e.is_regular_file() || e.path().extension() == ".md") continue;
      SCOPED_TRACE(e.path().filename().string());
      const std::string in = bytes(e.path());
      nlpss_fuzz::run(reinterpret_cast<const std::uint8_t*>(in.data()), in.size());
      ++runs;
    }
  EXPECT_GE(runs, 24u);
  EXPECT_EQ(filtered, 6u);  // the six valid catalogue files
}

// ---- normal orientation (issue 16, item 5) ---------------------------------------------

namespace {
// Exactly half of the normals flipped, chosen at random (seeded).
Point_list flip_half(Point_list pts, std::uint64_t seed)
{
  Rng rng(seed);
  std::vector<std::size_t> idx(pts.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  for (std::size_t i = idx.size() - 1; i > 0; --i) std::swap(idx[i], idx[std::size_t(rng.uniform() * double(i + 1)) % (i + 1)]);
  for (std::size_t k = 0; k < pts.size() / 2; ++k) pts[idx[k]].second = -pts[idx[k]].second;
  return pts;
}

auto reorient_np()
{
  return CGAL::NLPSS::parameters::reorient_normals(true).point_map(point_map()).normal_map(normal_map());
}

std::string percent(double x)
{
  char b[32];
  std::snprintf(b, sizeof b, "%.1f%%", 100 * x);
  return b;
}
} // namespace

// Half of the normals flipped at random and random signs: every entry point that takes a range
// throws an Invalid_point_set that gives the measured fraction and what to do; the input is untouched.
TEST(BadInput, InconsistentNormalOrientationThrowsWithTheFraction)
{
  const Mesh mesh = make_shape("bumpy_sphere");
  const Point_list oriented = sample(mesh, 3000, 0.005 * bbox_diagonal(mesh), 21);
  const Point_list pts = flip_half(oriented, 5);
  try {
    CGAL::PSS_sample_set_3 s(pts, np());
    ADD_FAILURE() << "accepted";
  } catch (const CGAL::NLPSS::Inconsistent_normal_orientation& e) {
    const std::string what = e.what();
    std::printf("half flipped: %s\n", what.c_str());
    EXPECT_NEAR(e.fraction(), 0.5, 0.03);
    EXPECT_EQ(e.threshold(), CGAL::PSS_sample_set_3::maximum_normal_orientation_disagreement);
    EXPECT_NE(what.find("NLPSS: invalid point set: the normals are not consistently oriented: " + percent(e.fraction()) +
                        " of the pairs of close neighbours have opposite normals"),
              std::string::npos) << what;
    EXPECT_NE(what.find("CGAL::mst_orient_normals"), std::string::npos) << what;
    EXPECT_NE(what.find("CGAL::NLPSS::parameters::reorient_normals(true)"), std::string::npos) << what;
  }
  Point_list copy = pts;
  using Invalid = CGAL::NLPSS::Invalid_point_set;
  EXPECT_THROW(CGAL::nlpss_smooth_point_set<CGAL::Parallel_tag>(copy, Parameters(), np()), Invalid);
  EXPECT_THROW(CGAL::nlpss_enhance_point_set<CGAL::Parallel_tag>(copy, Parameters(), 2.0, np()), Invalid);
  EXPECT_THROW(CGAL::nlpss_remove_outliers<CGAL::Parallel_tag>(copy, Parameters(), np()), Invalid);
  EXPECT_THROW(NLPSS(pts, Parameters(), np()), Invalid);
  EXPECT_THROW(APSS(pts, Length::spacings(6), np()), Invalid);
  EXPECT_TRUE(copy == pts) << "the input was modified";
  // Random signs (unoriented normals).
  Point_list unoriented = oriented;
  Rng rng(9);
  for (auto& p : unoriented)
    if (rng.uniform() < 0.5) p.second = -p.second;
  EXPECT_THROW(CGAL::PSS_sample_set_3(unoriented, np()), CGAL::NLPSS::Inconsistent_normal_orientation);
  // The constructors from arrays (the package's own, e.g. cell representatives) do not check.
  std::vector<Vector3> P, N;
  for (const auto& p : pts) {
    P.emplace_back(p.first.x(), p.first.y(), p.first.z());
    N.emplace_back(p.second.x(), p.second.y(), p.second.z());
  }
  const CGAL::PSS_sample_set_3 arrays(P, N);
  EXPECT_NEAR(arrays.normal_orientation_disagreement(), 0.5, 0.03);
  EXPECT_FALSE(arrays.normals_reoriented());
}

// reorient_normals(true): the half-flipped jet normals re-oriented by mst_orient_normals give
// the filtering RMS to the truth of the oriented input (measured: 1.000x on 4000 samples, every
// re-oriented normal agreeing with the truth-oriented one; the flipped normals taken as they
// are give 2.43x); the user's normals are untouched.
TEST(BadInput, ReorientedNormalsFilterAsWellAsOrientedOnes)
{
  const Mesh mesh = make_shape("bumpy_sphere");
  const Ground_truth truth(mesh);
  const Point_list oriented = sample(mesh, 4000, 0.005 * bbox_diagonal(mesh), 23);
  const Point_list flipped = flip_half(oriented, 6);
  Parameters prm;
  Point_list a = oriented;
  ASSERT_TRUE(CGAL::nlpss_smooth_point_set<CGAL::Parallel_tag>(a, prm, np()));
  const double rms_oriented = truth.errors(a).rms;
  // Re-oriented through the named parameter of the free function.
  Point_list b = flipped;
  const CGAL::PSS_sample_set_3 check(flipped, reorient_np());
  EXPECT_TRUE(check.normals_reoriented());
  EXPECT_LT(check.normal_orientation_disagreement(), 0.02);
  std::size_t agree = 0;
  for (std::size_t i = 0; i < oriented.size(); ++i)
    agree += check.normal(i).dot(Vector3(oriented[i].second.x(), oriented[i].second.y(), oriented[i].second.z())) > 0;
  ASSERT_TRUE(CGAL::nlpss_smooth_point_set<CGAL::Parallel_tag>(b, prm, reorient_np()));
  const double rms_reoriented = truth.errors(b).rms;
  // The flipped normals as they are (the constructor from arrays does not check).
  std::vector<Vector3> P, N;
  for (const auto& p : flipped) {
    P.emplace_back(p.first.x(), p.first.y(), p.first.z());
    N.emplace_back(p.second.x(), p.second.y(), p.second.z());
  }
  Point_list c = flipped;
  ASSERT_TRUE(CGAL::nlpss_smooth_point_set<CGAL::Parallel_tag>(c, NLPSS(std::make_shared<const CGAL::PSS_sample_set_3>(P, N), prm), np()));
  const double rms_flipped = truth.errors(c).rms;
  std::printf("RMS to the truth: oriented %.4g, half flipped and re-oriented %.4g (%.3fx), half flipped as given %.4g (%.2fx); "
              "re-oriented normals agreeing with the truth-oriented ones: %zu of %zu\n",
              rms_oriented, rms_reoriented, rms_reoriented / rms_oriented, rms_flipped, rms_flipped / rms_oriented, agree,
              oriented.size());
  EXPECT_LT(rms_reoriented, 1.05 * rms_oriented);
  EXPECT_GT(rms_flipped, 1.5 * rms_oriented);
  EXPECT_GE(agree, oriented.size() * 99 / 100);
  // The re-orientation works on the sample set's copy: the range keeps the normals given.
  Point_list d = flipped;
  const CGAL::PSS_sample_set_3 again(d, reorient_np());
  EXPECT_TRUE(d == flipped);
}

// Oriented inputs with sharp edges are accepted: fandisk (if the data set is present) and the
// facade, at noise 0, 0.5 % and 1 % of the diagonal, exact and jet normals oriented by the
// truth (the worst case of the measurement: the facade's jet normals at 1 %, 0.21).
TEST(BadInput, OrientedInputsWithSharpEdgesAreAccepted)
{
  std::vector<Mesh> meshes{make_shape("facade")};
  Mesh fandisk;
  if (load_mesh(std::string(NLPSS_SHARED_DATA) + "/cgal/meshes/fandisk.off", fandisk)) meshes.push_back(fandisk);
  else std::printf("fandisk.off not in %s: the facade only\n", NLPSS_SHARED_DATA);
  for (const Mesh& mesh : meshes)
    for (double sigma : {0.0, 0.005, 0.01})
      for (Normals normals : {Normals::exact, Normals::estimated}) {
        const Point_list pts = sample(mesh, 20000, sigma * bbox_diagonal(mesh), 31, normals);
        const std::string what = mesh.name + " sigma " + std::to_string(sigma) + (normals == Normals::exact ? " exact" : " jet");
        double d = -1;
        try {
          const CGAL::PSS_sample_set_3 s(pts, np());
          d = s.normal_orientation_disagreement();
        } catch (const CGAL::NLPSS::Invalid_point_set& e) {
          ADD_FAILURE() << what << ": " << e.what();
        }
        std::printf("%s: %.4f\n", what.c_str(), d);
        EXPECT_LT(d, 0.8 * CGAL::PSS_sample_set_3::maximum_normal_orientation_disagreement) << what;
      }
}

// Queries nobody should make, made anyway: a non-finite coordinate gives a NaN value flagged
// NOT_CONVERGED (and no crash: the searches found no neighbour and the fits indexed an empty
// neighbourhood); a finite query too far for its squared distances to be finite gives a
// finite value or a flagged NaN, and the implicit function says "outside" there.
namespace {
template <class Surface>
void expect_safe_queries(const Surface& surface, const std::string& what)
{
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const unsigned nc = CGAL::NLPSS::NOT_CONVERGED;
  for (const Vector3 x : {Vector3(nan, 0, 0), Vector3(0, inf, 0), Vector3(0, 0, -inf), Vector3(nan, nan, nan)}) {
    const CGAL::NLPSS::PSS_evaluation e = surface.evaluate(x);
    EXPECT_TRUE(std::isnan(e.value)) << what << ": value " << e.value;
    EXPECT_TRUE(e.flags & nc) << what;
    EXPECT_TRUE(surface.project(x).flags & nc) << what;
  }
  for (const Vector3 x : {Vector3(1e300, 0, 0), Vector3(0, -1e300, 1e300), Vector3(1e150, 0, 0), Vector3(0, 0, 1e20)}) {
    const CGAL::NLPSS::PSS_evaluation e = surface.evaluate(x);
    EXPECT_TRUE(std::isfinite(e.value) || (e.flags & nc)) << what << ": value " << e.value << " at " << x.transpose();
    const CGAL::NLPSS::PSS_projection p = surface.project(x);
    EXPECT_TRUE(p.point.allFinite() || (p.flags & nc)) << what << " at " << x.transpose();
  }
}

template <class Surface>
void expect_safe_implicit_function(const Surface& surface, const std::string& what)
{
  const auto f = CGAL::make_point_set_surface_implicit_function_3(surface);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (const Vector3 x : {Vector3(nan, 0, 0), Vector3(0, inf, 0), Vector3(0, 0, -inf)}) {
    EXPECT_TRUE(std::isnan(f.value(x))) << what;
    EXPECT_TRUE(std::isnan(f.distance_to_data(x))) << what;
    EXPECT_FALSE(f.unit_normal(x).allFinite()) << what;
  }
  for (const Vector3 x : {Vector3(1e300, 0, 0), Vector3(0, -1e300, 1e300), Vector3(1e150, 0, 0), Vector3(0, 0, 1e20)}) {
    EXPECT_GT(f.value(x), 0) << what << " at " << x.transpose();
    EXPECT_GT(f(K::Point_3(x.x(), x.y(), x.z())), 0) << what;
  }
}
} // namespace

TEST(BadInput, NonFiniteAndHugeQueriesGiveFlaggedNaNsOnEveryModel)
{
  const Mesh shape = make_shape("sphere");
  const Samples samples = std::make_shared<const CGAL::PSS_sample_set_3>(sample(shape, 2000, 0.003 * bbox_diagonal(shape), 7), np());
  const Length t = Length::spacings(4);
  expect_safe_queries(CGAL::SPSS_surface_3<K>(samples, t), "SPSS");
  expect_safe_queries(CGAL::IMLS_surface_3<K>(samples, t), "IMLS");
  expect_safe_queries(APSS(samples, t), "APSS");
  expect_safe_queries(CGAL::RIMLS_surface_3<K>(samples, t), "RIMLS");
  expect_safe_queries(CGAL::HPSS_surface_3<K>(samples, t), "HPSS");
  expect_safe_implicit_function(APSS(samples, t), "APSS implicit function");
  for (const auto ev : {CGAL::NLPSS::Evaluation::exact, CGAL::NLPSS::Evaluation::interpolated}) {
    Parameters prm;
    prm.evaluation = ev;
    const NLPSS nl(samples, prm);
    const std::string what = ev == CGAL::NLPSS::Evaluation::exact ? "NLPSS exact" : "NLPSS interpolated";
    expect_safe_queries(nl, what);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const CGAL::NLPSS::NLPSS_evaluation e = nl.evaluate_non_local(Vector3(nan, 0, 0));
    EXPECT_TRUE(std::isnan(e.value) && std::isnan(e.displacement) && (e.flags & CGAL::NLPSS::NOT_CONVERGED)) << what;
    expect_safe_implicit_function(nl, what + " implicit function");
  }
  // The searches themselves find nothing at a non-finite point.
  std::vector<CGAL::NLPSS::Neighbor> nb(3);
  samples->k_nearest(Vector3(std::numeric_limits<double>::quiet_NaN(), 0, 0), 8, nb);
  EXPECT_TRUE(nb.empty());
  samples->radius_search(Vector3(0, std::numeric_limits<double>::infinity(), 0), 1.0, nb);
  EXPECT_TRUE(nb.empty());
  EXPECT_TRUE(std::isnan(samples->nearest(Vector3(0, 0, std::numeric_limits<double>::quiet_NaN())).second));
}
