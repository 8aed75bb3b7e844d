// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Tests of the non-local operator and its applications against ground truth.
#include <CGAL/Non_local_point_set_surface_3.h>
#include <CGAL/nlpss_point_set_processing.h>
#include <CGAL/point_set_surface_projection.h>
#include <CGAL/SPSS_surface_3.h>

#include <gtest/gtest.h>
#include <nlpss_test_shapes.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <random>

using namespace nlpss_test;
using CGAL::NLPSS::Length;
using CGAL::NLPSS::Parameters;
using CGAL::NLPSS::Vector3;
using Samples = std::shared_ptr<const CGAL::PSS_sample_set_3>;
using NLPSS = CGAL::Non_local_point_set_surface_3<K>;
using NLPSS_seq = CGAL::Non_local_point_set_surface_3<K, CGAL::APSS_surface_3<K>, CGAL::Sequential_tag>;

namespace {
Samples make_samples(const Point_list& pts) { return std::make_shared<const CGAL::PSS_sample_set_3>(pts, np()); }

std::vector<Vector3> filtered(const NLPSS& s)
{
  std::vector<Vector3> out(s.samples().size());
  CGAL::NLPSS::internal::parallel_for<CGAL::Parallel_tag>(out.size(), [&](std::size_t i) { out[i] = s.project_sample(i).point; });
  return out;
}
Point_list as_points(const Point_list& base, const std::vector<Vector3>& v)
{
  Point_list p = base;
  for (std::size_t i = 0; i < v.size(); ++i) p[i].first = Point(v[i].x(), v[i].y(), v[i].z());
  return p;
}
// Mean unoriented angle (degrees) between the normals of `pts` and the true surface's.
double mean_normal_error(const Ground_truth& gt, const Point_list& pts)
{
  double s = 0;
  for (const auto& p : pts) {
    const double c = std::abs(p.second * gt.distance_and_normal(p.first).second) / std::sqrt(p.second.squared_length());
    s += std::acos((std::min)(1.0, c)) * 180 / M_PI;
  }
  return s / double(pts.size());
}
// The RMS of APSS at its best scale of a sweep, that scale and the mean normal error there.
double best_apss_rms(const Samples& s, const Point_list& pts, const Ground_truth& gt, double& best_t, double* best_normal_deg = nullptr)
{
  double best = 1e300;
  for (double t : {2, 3, 4, 6, 8, 10, 15}) {
    Point_list p = pts;
    CGAL::project_onto_point_set_surface<CGAL::Parallel_tag>(p, CGAL::APSS_surface_3<K>(s, Length::spacings(t)), np());
    const double e = gt.errors(p).rms;
    if (e < best) {
      best = e;
      best_t = t;
      if (best_normal_deg) *best_normal_deg = mean_normal_error(gt, p);
    }
  }
  return best;
}
} // namespace

// The normal of the result surface (internal/Height_field_normal.h): exact on planes and
// quadrics whatever the first guess, the first guess itself where the points cannot say more.
TEST(NLPSS, HeightFieldNormalIsExactOnQuadricsAndFallsBackOnDegeneratePoints)
{
  using CGAL::NLPSS::internal::Fixed_radius_grid;
  using CGAL::NLPSS::internal::height_field_normal;
  const Vector3 n_true = Vector3(0.3, -0.2, 1).normalized();
  const Vector3 a = n_true.cross(Vector3::UnitX()).normalized(), b = n_true.cross(a);
  const Vector3 c(0.1, 0.2, 0.3);
  const Vector3 n0 = Vector3(0.5, 0.1, 1).normalized(); // 25 degrees off
  auto on_surface = [&](double u, double v, double k) { return Vector3(c + u * a + v * b + k * (u * u - 0.5 * u * v + 2 * v * v) * n_true); };
  auto grid_on = [&](double k) {
    std::vector<Vector3> pts;
    for (int i = -6; i <= 6; ++i)
      for (int j = -6; j <= 6; ++j) pts.push_back(on_surface(0.03 * i, 0.03 * j, k));
    return Fixed_radius_grid(pts, Vector3(-2, -2, -2), 0.2);
  };
  // A plane is a linear height field in any frame: exact from a guess 25 degrees off.
  EXPECT_NEAR(height_field_normal(grid_on(0), c, n0).dot(n_true), 1.0, 1e-12);
  EXPECT_NEAR(height_field_normal(grid_on(0), c, -n0).dot(n_true), -1.0, 1e-12) << "oriented like n0";
  // A quadric is a quadratic height field in its own frame (exact there); in a tilted frame it
  // is not, and the slope at c is off by the cubic terms. Curvature up to 2 (1 / r = 5): the
  // fit removes all but about 1 % of the guess's error (measured 0.2 degrees of 25).
  EXPECT_NEAR(height_field_normal(grid_on(0.5), c, n_true).dot(n_true), 1.0, 1e-12);
  for (double k : {0.1, 0.5})
    for (double guess_deg : {5.0, 25.0}) {
      const Vector3 g = (n_true + std::tan(guess_deg * M_PI / 180) * a).normalized();
      const double e = std::acos((std::min)(1.0, height_field_normal(grid_on(k), c, g).dot(n_true))) * 180 / M_PI;
      EXPECT_LT(e, 0.02 * guess_deg) << "k = " << k << ", guess off by " << guess_deg << " degrees";
    }
  { // 6 to 11 points: the plane through them
    std::vector<Vector3> pts;
    for (int i = 0; i < 8; ++i) pts.push_back(on_surface(0.05 * std::cos(i), 0.05 * std::sin(2.0 * i), 0));
    const Fixed_radius_grid grid(pts, Vector3(-2, -2, -2), 0.2);
    EXPECT_NEAR(height_field_normal(grid, c, n0).dot(n_true), 1.0, 1e-12);
  }
  auto expect_n0 = [&](const std::vector<Vector3>& pts, const Vector3& at, const char* what) {
    const Fixed_radius_grid grid(pts, Vector3(-2, -2, -2), 0.2);
    const Vector3 n = height_field_normal(grid, at, n0);
    EXPECT_TRUE(n.allFinite()) << what;
    EXPECT_EQ(n, n0) << what;
  };
  std::vector<Vector3> line, few, far;
  for (int i = -10; i <= 10; ++i) line.push_back(c + 0.01 * i * a + 0.002 * i * n_true);
  for (int i = 0; i < 5; ++i) few.push_back(on_surface(0.05 * std::cos(i), 0.05 * std::sin(i), 0));
  for (int i = 0; i < 30; ++i) far.push_back(c + Vector3(1, 1, 1) + 0.01 * i * a);
  expect_n0(line, c, "collinear points");
  expect_n0(few, c, "five points");
  expect_n0({c}, c, "the point alone");
  expect_n0({}, c, "no point");
  expect_n0(far, c, "no point within r");
  std::vector<Vector3> dup(40, c); // duplicates of c: no slope
  expect_n0(dup, c, "duplicates");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Fixed_radius_grid grid(line, Vector3(-2, -2, -2), 0.2);
  EXPECT_EQ(height_field_normal(grid, Vector3(nan, 0, 0), n0), n0);
  EXPECT_FALSE(height_field_normal(grid, c, Vector3(nan, 0, 0)).allFinite()) << "NaN guess passed through, not invented";
}

TEST(NLPSS, NoiseFreePlaneGivesZero)
{
  Point_list pts;
  Rng rng(5);
  for (int i = 0; i < 3000; ++i) pts.emplace_back(Point(2 * rng.uniform(), 2 * rng.uniform(), 0.25), Vector(0, 0, 1));
  NLPSS s(make_samples(pts), Parameters());
  for (int i = 0; i < 50; ++i) {
    const Vector3 x(0.5 + rng.uniform(), 0.5 + rng.uniform(), 0.25 + 0.1 * (rng.uniform() - 0.5));
    EXPECT_NEAR(s.evaluate(x).value, x.z() - 0.25, 1e-9);
    EXPECT_NEAR(s.project(x).point.z(), 0.25, 1e-9);
  }
}

// The paper's claim (ii): with a huge alpha the NLPSS is its local model at the fallback
// scale, at the samples and away from them (its projection started where NLPSS starts it);
// with alpha = 0 it is the non-local mean alone.
TEST(NLPSS, HugeAlphaGivesTheLocalModelAndZeroTheNonLocalMean)
{
  const Mesh mesh = make_shape("bumpy_sphere");
  const Point_list pts = sample(mesh, 4000, 0.005 * bbox_diagonal(mesh), 3);
  const auto samples = make_samples(pts);
  Parameters prm;
  prm.alpha = 1e12;
  NLPSS s(samples, prm);
  const auto& f = s.fallback_surface();
  const double sp = samples->average_spacing();
  for (std::size_t i = 0; i < samples->size(); i += 97) {
    EXPECT_LT(s.confidence(i), 1e-6);
    // The local model's projection started at the base point or, where that landed far away,
    // at the point itself (both within the projection's tolerance of each other here).
    auto from_either_start = [&](const Vector3& result, const Vector3& p, const Vector3& b) {
      return (std::min)((result - f.project(p, &b).point).norm(), (result - f.project(p).point).norm());
    };
    EXPECT_LT(from_either_start(s.project_sample(i).point, samples->point(i), s.base_point(i)), 1e-6 * sp);
    const Vector3 x = samples->point(i) + 0.7 * sp * samples->normal(i);
    EXPECT_NEAR(s.evaluate(x).value, f.evaluate(x).value, 1e-6 * sp);
    EXPECT_LT(from_either_start(s.project(x).point, x, s.evaluate_non_local(x).base_point), 1e-6 * sp);
    EXPECT_LT((s.project(x).point - f.project(x).point).norm(), 1e-2 * f.scale());
  }
  prm.alpha = 0;
  NLPSS z(samples, prm);
  for (std::size_t i = 0; i < samples->size(); i += 97) {
    EXPECT_EQ(z.confidence(i), 1.0);
    EXPECT_LT((z.project_sample(i).point - (z.base_point(i) + z.non_local_displacement(i) * z.base_normal(i))).norm(), 1e-12);
  }
}

// At a large fallback scale on noisy input the fallback fits cell representatives (cubes of
// t_f / 7.5, at most twice the noise: here 16 s / 7.5 = 0.085, the noise 0.054), as S_t0 does: where it alone makes the result (a huge
// alpha), the result is as close to the truth as with the fallback over the samples (no
// cells: coarse_cell = 0). (On clean input the fallback stays over the samples: the catalogue's
// exact spheres are reproduced to 1e-6, test_reliability.)
TEST(NLPSS, FallbackOverCellsIsAsAccurateAsOverTheSamples)
{
  const Mesh mesh = make_shape("bumpy_sphere");
  const Ground_truth gt(mesh);
  const Point_list pts = sample(mesh, 20000, 0.015 * bbox_diagonal(mesh), 4);
  const auto samples = make_samples(pts);
  Parameters prm;
  prm.alpha = 1e12;
  prm.fallback_scale = Length::spacings(16);
  const NLPSS cells(samples, prm);
  prm.coarse_cell = Length::spacings(0);
  const NLPSS plain(samples, prm);
  EXPECT_LT(cells.fallback_surface().samples().size(), 3 * samples->size() / 4);
  EXPECT_EQ(&plain.fallback_surface().samples(), &plain.fine_surface().samples());
  const double with_cells = gt.errors(as_points(pts, filtered(cells))).rms, without = gt.errors(as_points(pts, filtered(plain))).rms;
  std::printf("fallback at 16 s: RMS %.6g over cells (%zu representatives), %.6g over the samples, noisy %.6g\n",
              with_cells, cells.fallback_surface().samples().size(), without, gt.errors(pts).rms);
  EXPECT_LT(with_cells, 1.01 * without);
  EXPECT_LT(with_cells, 0.7 * gt.errors(pts).rms);
}

// No sample moves onto another part of the surface. CGAL's elephant, 10 000 samples at sigma
// 1 %: S_t0 at the default 22 s merges thin parts that lie close together, and the fallback's
// projections started at Pi^t0(p_i) converged onto the other part for 0.44 % of the samples
// (farther than 6 sigma from the points they were drawn at, where a correct filter leaves
// about 1e-8 of them; 1.4 % at 50k); the RMS to the truth hardly sees it, those samples are
// on the surface. Started again at the sample where that landing is farther than 3 sigma-hat
// from it: 0.04 %, as always from the sample and as APSS at its best scale (started at the
// sample only where Pi^t0(p_i) is farther than 3 sigma from it: 0.14 %). The public
// projection of a sample gives the same.
TEST(NLPSS, NoSampleMovesOntoAnotherPart)
{
  Mesh mesh;
  if (!load_mesh(std::string(NLPSS_SHARED_DATA) + "/cgal/meshes/elephant.off", mesh)) GTEST_SKIP() << "no elephant.off";
  const double sigma = 0.01 * bbox_diagonal(mesh);
  std::vector<Point> clean;
  const Point_list pts = sample(mesh, 10000, sigma, 1, Normals::estimated, 1.0, &clean);
  const NLPSS s(make_samples(pts), Parameters());
  const std::vector<Vector3> out = filtered(s);
  std::size_t stray = 0, stray_public = 0;
  auto far = [&](const Vector3& p, std::size_t i) {
    return (p - Vector3(clean[i].x(), clean[i].y(), clean[i].z())).norm() > 6 * sigma;
  };
  for (std::size_t i = 0; i < out.size(); ++i) {
    stray += far(out[i], i);
    if (i % 10 == 0) stray_public += far(s.project(s.samples().point(i)).point, i);
  }
  std::printf("elephant 1 %%: %zu of %zu samples moved farther than 6 sigma (of every 10th by project(): %zu)\n", stray,
              out.size(), stray_public);
  EXPECT_LE(stray, out.size() / 1000);
  EXPECT_LE(stray_public, out.size() / 10000 + 1);
}

// The fallback scale: small where the local model fits the clean samples to the precision of
// their sampling, larger with noise; a given scale is used as it is.
TEST(NLPSS, FallbackScaleIsCrossValidated)
{
  const Mesh mesh = make_shape("dimpled_sphere");
  const double diag = bbox_diagonal(mesh);
  auto chosen = [&](double sigma, std::optional<Length> given = std::nullopt) {
    const auto samples = make_samples(sample(mesh, 20000, sigma * diag, 5));
    Parameters prm;
    prm.fallback_scale = given;
    const NLPSS s(samples, prm);
    const auto& sel = s.fallback_scale_selection();
    EXPECT_EQ(sel.scale, s.fallback_surface().scale());
    EXPECT_EQ(sel.automatic, !given);
    // 4000 queries, in the last pass of the automatic choice 3 times as many (an integer
    // stride once made them all 20 000 samples).
    EXPECT_EQ(sel.queries, given ? 4000u : 12000u);
    std::printf("sigma %.2f %%: fallback scale %.3g s (cv rms %.3g)\n", 100 * sigma, sel.scale / samples->average_spacing(),
                sel.prediction_rms);
    return sel.scale / samples->average_spacing();
  };
  EXPECT_LE(chosen(0.0), 3.0);
  EXPECT_GE(chosen(0.005), 6.0);
  EXPECT_NEAR(chosen(0.005, Length::spacings(4.5)), 4.5, 1e-12);
}

// Noise-free input keeps the accuracy of the local APSS at a fine scale: where no patch is
// similar within the (tiny) h, the result is the local model, not the coarse surface.
struct Clean_case { const char* shape; std::size_t n; };
// The automatic fine scale: 5 times the noise the fallback's cross-validation estimates, 3 s
// on clean input; on noisy input the patches then see the relief above their values' noise.
TEST(NLPSS, AutomaticFineScaleFollowsTheNoise)
{
  const Mesh mesh = make_shape("dimpled_sphere");
  const Ground_truth gt(mesh);
  const double diag = bbox_diagonal(mesh);
  auto run = [&](double sigma, std::optional<Length> t1, double& rms) {
    const Point_list pts = sample(mesh, 20000, sigma * diag, 9);
    const auto samples = make_samples(pts);
    Parameters prm;
    prm.t1 = t1;
    const NLPSS s(samples, prm);
    const double sp = samples->average_spacing(), noise = s.fallback_scale_selection().prediction_rms;
    if (t1) EXPECT_EQ(s.t1(), t1->resolve(sp));
    else EXPECT_EQ(s.t1(), Parameters::automatic_t1(noise, sp, s.t0()));
    if (sigma > 0) {
      EXPECT_GT(noise, 0.98 * sigma * diag) << "the noise estimate";
      EXPECT_LT(noise, 1.15 * sigma * diag) << "the noise estimate";
    }
    rms = gt.errors(as_points(pts, filtered(s))).rms;
    std::printf("sigma %.2f %%: t1 %.3g s (noise %.3g, true %.3g), rms %.5g\n", 100 * sigma, s.t1() / sp, noise, sigma * diag, rms);
    return s.t1() / sp;
  };
  double clean = 0, a05 = 0, a1 = 0, f1 = 0;
  EXPECT_EQ(run(0.0, std::nullopt, clean), Parameters::automatic_t1_minimum);
  const double t05 = run(0.005, std::nullopt, a05), t10 = run(0.01, std::nullopt, a1);
  EXPECT_GT(t05, Parameters::automatic_t1_minimum);
  EXPECT_GT(t10, 1.5 * t05) << "t1 grows with the noise";
  EXPECT_NEAR(run(0.01, Length::spacings(3), f1), 3.0, 1e-12);
  EXPECT_LT(a1, 0.95 * f1) << "the automatic t1 against the former default, 3 s, at sigma 1 %";
}

class NLPSS_clean : public ::testing::TestWithParam<Clean_case> {};

TEST_P(NLPSS_clean, NoiseFreeInputKeepsTheLocalModelsAccuracy)
{
  const Clean_case c = GetParam();
  Mesh mesh;
  if (std::string(c.shape) == "fandisk") {
    if (!load_mesh(std::string(NLPSS_SHARED_DATA) + "/cgal/meshes/fandisk.off", mesh)) GTEST_SKIP() << "no fandisk.off";
  } else {
    mesh = make_shape(c.shape);
  }
  const Ground_truth gt(mesh);
  const Point_list pts = sample(mesh, c.n, 0.0, 23);
  const auto samples = make_samples(pts);
  Point_list apss = pts;
  CGAL::project_onto_point_set_surface<CGAL::Parallel_tag>(apss, CGAL::APSS_surface_3<K>(samples, Length::spacings(3)), np());
  const NLPSS s(samples, Parameters());
  const double local = gt.errors(apss).rms, nl = gt.errors(as_points(pts, filtered(s))).rms;
  std::printf("%s, %zu noise-free samples: APSS at 3 s %.4g, NLPSS %.4g (%.3fx), fallback %.3g s\n", c.shape, c.n, local, nl,
              nl / local, s.fallback_surface().scale() / samples->average_spacing());
  EXPECT_LE(nl, 1.1 * local);
}

INSTANTIATE_TEST_SUITE_P(Shapes, NLPSS_clean,
                         ::testing::Values(Clean_case{"dimpled_sphere", 20000}, Clean_case{"ridged_torus", 20000},
                                           Clean_case{"studded_plane", 20000}, Clean_case{"facade", 30000},
                                           Clean_case{"fandisk", 20000}),
                         [](const ::testing::TestParamInfo<Clean_case>& i) { return std::string(i.param.shape); });

TEST(NLPSS, InvariantUnderSimilarityAndDescriptorsOfRotatedCopyMatch)
{
  const Mesh mesh = make_shape("bumpy_sphere");
  const Point_list pts = sample(mesh, 6000, 0.003 * bbox_diagonal(mesh), 4);
  const auto samples = make_samples(pts);
  const double scale = 12.5;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(1.1, Vector3(-1, 2, 0.5).normalized()).toRotationMatrix();
  const Vector3 tr(-50, 7, 300);
  std::vector<Vector3> P, N;
  for (std::size_t i = 0; i < samples->size(); ++i) {
    P.push_back(scale * (R * samples->point(i)) + tr);
    N.push_back(R * samples->normal(i));
  }
  // S_t0 over the samples: the default's cell representatives lie on an axis-aligned grid,
  // which a rotation changes (the result then differs at the level of the grid's effect).
  // Two passes with the exact sum: the clustered sum's choices (which clusters it sums whole)
  // follow the 1e-5 differences of the first pass's result normals, and the second pass's
  // results then differ by up to 2.4e-3 s (measured), within the sum's approximation error.
  for (const int passes : {1, 2}) {
    Parameters prm;
    prm.coarse_cell = Length::spacings(0);
    prm.passes = passes;
    if (passes > 1) prm.sum = CGAL::NLPSS::Sum::exact;
    NLPSS a(samples, prm);
    NLPSS b(std::make_shared<const CGAL::PSS_sample_set_3>(P, N), prm);
    EXPECT_NEAR(b.h(), scale * a.h(), 1e-6 * b.h());
    double desc_err = 0, desc_scale = 0, pos_err = 0;
    for (std::size_t i = 0; i < samples->size(); i += 13) {
      const auto da = a.descriptor(i), db = b.descriptor(i);
      for (std::size_t k = 0; k < da.size(); ++k) {
        desc_err = (std::max)(desc_err, double(std::abs(scale * da[k] - db[k])));
        desc_scale = (std::max)(desc_scale, double(std::abs(db[k])));
      }
      const Vector3 pa = a.project_sample(i).point, pb = b.project_sample(i).point;
      pos_err = (std::max)(pos_err, (scale * (R * pa) + tr - pb).norm() / b.samples().average_spacing());
    }
    std::printf("rotated copy, %d pass(es): max descriptor difference %.3g (of max |value| %.3g), max position difference %.3g s\n",
                passes, desc_err, desc_scale, pos_err);
    EXPECT_LT(desc_err, 1e-4 * desc_scale);
    EXPECT_LT(pos_err, 1e-4);
  }
}

// The construction runs over a spatially ordered copy of the samples: the order of the input
// must not matter, and every per-sample result must come back to the user's index.
TEST(NLPSS, InputOrderDoesNotMatter)
{
  const Mesh mesh = make_shape("dimpled_sphere");
  const Point_list pts = sample(mesh, 8000, 0.004 * bbox_diagonal(mesh), 9);
  std::vector<std::size_t> perm(pts.size());
  for (std::size_t i = 0; i < perm.size(); ++i) perm[i] = i;
  std::mt19937 rng(3);
  std::shuffle(perm.begin(), perm.end(), rng);
  Point_list shuffled;
  for (std::size_t i : perm) shuffled.push_back(pts[i]);
  NLPSS a(make_samples(pts), Parameters());
  NLPSS b(make_samples(shuffled), Parameters());
  const auto sa = CGAL::PSS_sample_set_3::spatially_ordered(a.samples());
  ASSERT_EQ(sa->size(), pts.size());
  EXPECT_EQ(sa->average_spacing(), a.samples().average_spacing());
  for (std::size_t k = 0; k < sa->size(); k += 97) EXPECT_EQ(sa->point(k), a.samples().point(a.samples().spatial_order()[k]));
  double pos = 0, disp = 0, conf = 0;
  for (std::size_t j = 0; j < perm.size(); ++j) {
    const std::size_t i = perm[j];  // b's sample j is a's sample i
    EXPECT_EQ(b.samples().point(j), a.samples().point(i));
    pos = (std::max)(pos, (a.project_sample(i).point - b.project_sample(j).point).norm());
    disp = (std::max)(disp, std::abs(a.non_local_displacement(i) - b.non_local_displacement(j)));
    conf = (std::max)(conf, std::abs(a.confidence(i) - b.confidence(j)));
  }
  const double s = a.samples().average_spacing();
  std::printf("shuffled input: max position difference %.3g s, m_NL %.3g s, lambda %.3g\n", pos / s, disp / s, conf);
  EXPECT_LT(pos, 1e-9 * s);
  EXPECT_LT(disp, 1e-9 * s);
  EXPECT_LT(conf, 1e-9);
  // The per-sample accessors read the user's sample: its base point is its coarse projection.
  for (std::size_t i = 0; i < pts.size(); i += 211) {
    const Vector3 c = a.coarse_surface().project(a.samples().point(i)).point;
    EXPECT_LT((c - a.base_point(i)).norm(), 1e-3 * s);
    EXPECT_NEAR(a.displacement(i), (a.samples().point(i) - a.base_point(i)).dot(a.base_normal(i)), 1e-9 * s);
  }
  const std::vector<double> w = a.weights_of_sample(5);
  ASSERT_EQ(w.size(), pts.size());
  EXPECT_EQ(w[5], 0.0);  // the sample itself is in its exclusion ball
}

TEST(NLPSS, ProjectionIsIdempotentAndMatchesSamplePath)
{
  const Mesh mesh = make_shape("torus");
  const Point_list pts = sample(mesh, 4000, 0.005 * bbox_diagonal(mesh), 8);
  NLPSS s(make_samples(pts), Parameters());
  for (std::size_t i = 0; i < 4000; i += 397) {
    const auto a = s.project_sample(i);
    const auto b = s.project(s.samples().point(i));
    EXPECT_LT((a.point - b.point).norm(), 1e-6 * s.samples().average_spacing());
    // The normal fit's frame is the blend of n^t0 with the fallback's normal, which the
    // construction takes at the fallback's projection and project() at the point (measured
    // up to 9.4e-5 apart).
    EXPECT_LT((a.normal - b.normal).norm(), 1e-3);
    // Idempotence off the samples, up to the blend with the fallback: its projection moves the
    // image along S_t0 (measured up to 1.7e-3 s), which moves the base point and the weights.
    // (At a sample the leave-one-out patch is used, so the projection of a sample and of its
    // image use slightly different descriptors.)
    const Vector3 x = s.samples().point(i) + 0.3 * s.samples().average_spacing() * Vector3(0.6, -0.48, 0.64);
    const auto d = s.project(x);
    const auto c = s.project(d.point);
    EXPECT_LT((c.point - d.point).norm(), 5e-3 * s.samples().average_spacing());
  }
}

TEST(NLPSS, SequentialEqualsParallelBitForBit)
{
  const Mesh mesh = make_shape("ridged_torus");
  const Point_list pts = sample(mesh, 4000, 0.005 * bbox_diagonal(mesh), 9);
  const auto samples = make_samples(pts);
  NLPSS par(samples, Parameters());
  NLPSS_seq seq(samples, Parameters());
  NLPSS again(samples, Parameters());
  ASSERT_EQ(par.h(), seq.h());
  for (std::size_t i = 0; i < samples->size(); ++i) {
    ASSERT_EQ(par.base_point(i), seq.base_point(i));
    ASSERT_EQ(par.descriptor(i), seq.descriptor(i));
  }
  for (std::size_t i = 0; i < samples->size(); ++i) ASSERT_EQ(par.project_sample(i).point, seq.project_sample(i).point);
  const auto a = filtered(par), b = filtered(again);
  for (std::size_t i = 0; i < a.size(); i += 7) ASSERT_EQ(a[i], b[i]);
  Point_list p1 = pts, p2 = pts;
  CGAL::nlpss_smooth_point_set<CGAL::Sequential_tag>(p1, Parameters(), np());
  CGAL::nlpss_smooth_point_set<CGAL::Parallel_tag>(p2, Parameters(), np());
  for (std::size_t i = 0; i < p1.size(); ++i) ASSERT_EQ(p1[i], p2[i]);
}

TEST(NLPSS, EnhancementBetaOneIsFilteringBetaZeroIsCoarse)
{
  const Mesh mesh = make_shape("bumpy_sphere");
  const Point_list pts = sample(mesh, 4000, 0.004 * bbox_diagonal(mesh), 10);
  NLPSS s(make_samples(pts), Parameters());
  Point_list f = pts, e1 = pts, e0 = pts, e2 = pts;
  ASSERT_TRUE(CGAL::nlpss_smooth_point_set<CGAL::Parallel_tag>(f, s, np()));
  ASSERT_TRUE(CGAL::nlpss_enhance_point_set<CGAL::Parallel_tag>(e1, s, 1.0, np()));
  ASSERT_TRUE(CGAL::nlpss_enhance_point_set<CGAL::Parallel_tag>(e0, s, 0.0, np()));
  ASSERT_TRUE(CGAL::nlpss_enhance_point_set<CGAL::Parallel_tag>(e2, s, 2.0, np()));
  double spread0 = 0, spread2 = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    ASSERT_EQ(f[i], e1[i]);
    const Vector3 b = s.base_point(i);
    EXPECT_LT((Vector3(e0[i].first.x(), e0[i].first.y(), e0[i].first.z()) - b).norm(), 1e-12);
    spread0 += (Vector3(f[i].first.x(), f[i].first.y(), f[i].first.z()) - b).squaredNorm();
    spread2 += (Vector3(e2[i].first.x(), e2[i].first.y(), e2[i].first.z()) - b).squaredNorm();
  }
  EXPECT_NEAR(spread2, 4 * spread0, 1e-9 * spread2);
  EXPECT_THROW(CGAL::nlpss_enhance_point_set<CGAL::Parallel_tag>(e2, s, std::nan(""), np()), CGAL::NLPSS::Invalid_parameter);
}

TEST(NLPSS, OutlierScoresFindInjectedOutliers)
{
  const Mesh mesh = make_shape("bumpy_sphere");
  Point_list pts = sample(mesh, 6000, 0.003 * bbox_diagonal(mesh), 12);
  Rng rng(13);
  const std::size_t n_out = 60;
  std::vector<char> truth(pts.size(), 0);
  for (std::size_t k = 0; k < n_out; ++k) {
    const std::size_t i = std::size_t(rng.uniform() * pts.size());
    if (truth[i]) continue;
    truth[i] = 1;
    const Vector d = pts[i].first - CGAL::ORIGIN;
    const double off = (0.05 + 0.1 * rng.uniform()) * (rng.uniform() < 0.5 ? -1 : 1);
    pts[i].first = pts[i].first + off * d / std::sqrt(d.squared_length());
  }
  std::size_t injected = 0;
  for (char c : truth) injected += c;
  NLPSS s(make_samples(pts), Parameters());
  const auto score = CGAL::nlpss_outlier_scores<CGAL::Parallel_tag>(s);
  // Flag the injected fraction with the largest scores.
  std::vector<std::size_t> order(score.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return score[a] > score[b]; });
  std::size_t tp = 0;
  for (std::size_t k = 0; k < injected; ++k) tp += truth[order[k]];
  const double precision = double(tp) / injected, recall = precision;
  std::printf("outliers: %zu injected, precision %.3f recall %.3f\n", injected, precision, recall);
  EXPECT_GE(precision, 0.95);
  // Removal keeps the order of the kept samples.
  Point_list q = pts;
  auto it = CGAL::nlpss_remove_outliers<CGAL::Parallel_tag>(q, s, np().threshold_percent(100.0 * injected / pts.size()));
  const std::size_t kept = std::distance(q.begin(), it);
  EXPECT_EQ(kept, pts.size() - std::size_t(std::floor(100.0 * injected / pts.size() / 100.0 * pts.size())));
  std::size_t j = 0;
  for (std::size_t i = 0; i < pts.size() && j < kept; ++i)
    if (q[j] == pts[i]) ++j;
  EXPECT_EQ(j, kept);
}

// The approximate sums against the exact one on 12 000 samples (more than the clustered sum's
// exact and sampled budgets, 3072 + 4096 samples, so that its sampling is exercised).
TEST(NLPSS, IndexedAndClusteredSumsStayCloseToExactSum)
{
  const Mesh mesh = make_shape("dimpled_sphere");
  const Ground_truth gt(mesh);
  const Point_list pts = sample(mesh, 12000, 0.005 * bbox_diagonal(mesh), 17);
  const auto samples = make_samples(pts);
  Parameters exact;
  exact.sum = CGAL::NLPSS::Sum::exact;
  NLPSS a(samples, exact);
  const auto pa = filtered(a);
  const double ra = gt.errors(as_points(pts, pa)).rms;
  for (const auto policy : {CGAL::NLPSS::Sum::indexed, CGAL::NLPSS::Sum::clustered}) {
    Parameters p;
    p.sum = policy;
    NLPSS b(samples, p);
    const auto pb = filtered(b);
    const double rb = gt.errors(as_points(pts, pb)).rms;
    double mean_df = 0;
    for (std::size_t i = 0; i < pa.size(); ++i) mean_df += std::abs(a.non_local_displacement(i) - b.non_local_displacement(i));
    mean_df /= double(pa.size());
    const char* name = policy == CGAL::NLPSS::Sum::indexed ? "indexed" : "clustered";
    std::printf("%s vs exact sum: RMS %.5g vs %.5g (%+.2f %%), mean |f_NL difference| %.3g s\n", name, rb, ra,
                100 * (rb / ra - 1), mean_df / samples->average_spacing());
    EXPECT_LT(rb, 1.03 * ra) << name;
    EXPECT_GT(rb, 0.97 * ra) << name;  // an approximation, not another estimator
    EXPECT_LT(mean_df, 0.05 * samples->average_spacing()) << name;
  }
  Parameters legacy;
  legacy.exact_sum = true;  // the compatibility alias
  EXPECT_EQ(legacy.sum_policy(), CGAL::NLPSS::Sum::exact);
}

// The fits of a patch select their neighbours from one pool: the same neighbourhoods as the
// kd-tree's, so the same values (up to the order of the sums).
TEST(NLPSS, PooledNeighbourSearchGivesTheKdTreeFits)
{
  const Mesh mesh = make_shape("bumpy_sphere");
  const Point_list pts = sample(mesh, 5000, 0.003 * bbox_diagonal(mesh), 5);
  const auto samples = make_samples(pts);
  const CGAL::APSS_surface_3<K> fine(samples, Length::spacings(3));
  const double s = samples->average_spacing();
  CGAL::NLPSS::internal::Neighbor_pool pool;
  std::vector<CGAL::NLPSS::Neighbor> found;
  pool.fill(*samples, samples->point(100), 8 * s, found);
  int pooled = 0;
  for (int k = 0; k < 200; ++k) {
    const Vector3 x = pool.center + s * Vector3(std::sin(1.3 * k), std::cos(0.7 * k), std::sin(0.3 * k + 1)) * (0.05 * (k % 60));
    const double plain = fine.evaluate(x).value;
    double in_pool;
    {
      CGAL::NLPSS::internal::Fit_context guard(*samples, pool);
      in_pool = fine.evaluate(x).value;
    }
    EXPECT_NEAR(in_pool, plain, 1e-12 * s) << k;
    pooled += (x - pool.center).norm() + 3 * s <= pool.radius;
  }
  EXPECT_GT(pooled, 100);  // most fits came from the pool
}

// Every sample set has its own fit view: leaving a sample out of one set neither hides another
// set's candidate pool nor changes that set's fits, and the views are restored in order.
TEST(NLPSS, FitViewsArePerSampleSet)
{
  const Mesh mesh = make_shape("bumpy_sphere");
  const Point_list pts = sample(mesh, 4000, 0.003 * bbox_diagonal(mesh), 6);
  const auto a = make_samples(pts);
  const auto b = CGAL::PSS_sample_set_3::cell_representatives(*a, 2 * a->average_spacing());
  namespace I = CGAL::NLPSS::internal;
  const double s = a->average_spacing();
  const CGAL::APSS_surface_3<K> on_a(a, Length::spacings(4));
  const CGAL::APSS_surface_3<K> on_b = on_a.over(b, 4 * s);
  const Vector3 x = a->point(7);
  const double fa = on_a.evaluate(x).value, fb = on_b.evaluate(x).value;
  I::Neighbor_pool pool;
  std::vector<CGAL::NLPSS::Neighbor> found;
  pool.fill(*b, x, 8 * s, found);
  {
    const I::Fit_context pooled(*b, pool);
    EXPECT_EQ(I::fit_view_of(*b).pool, &pool);
    {
      const I::Fit_context left_out(*a, 7);  // leaves sample 7 of a out, keeps b's pool
      EXPECT_EQ(I::fit_view_of(*b).pool, &pool);
      EXPECT_EQ(I::fit_view_of(*a).left_out, 7u);
      EXPECT_EQ(I::fit_view_of(*b).left_out, std::uint32_t(-1));
      EXPECT_NEAR(on_b.evaluate(x).value, fb, 1e-12 * s);
      EXPECT_GT(std::abs(on_a.evaluate(x).value - fa), 0.0);  // sample 7 lies in x's support
    }
    EXPECT_EQ(I::fit_view_of(*a).left_out, std::uint32_t(-1));
    EXPECT_EQ(I::fit_view_of(*b).pool, &pool);
  }
  EXPECT_EQ(I::fit_view_of(*b).pool, nullptr);
  EXPECT_EQ(on_a.evaluate(x).value, fa);
}

// S_t0 over cell representatives: masses add up to the sample count, the representatives lie
// among their samples, and the result stays close to S_t0 over the samples.
TEST(NLPSS, CoarseSurfaceOverCellRepresentatives)
{
  const Mesh mesh = make_shape("dimpled_sphere");
  const Ground_truth gt(mesh);
  const Point_list pts = sample(mesh, 10000, 0.005 * bbox_diagonal(mesh), 3);
  const auto samples = make_samples(pts);
  const double s = samples->average_spacing(), cell = 3.75 * s;
  const auto reps = CGAL::PSS_sample_set_3::cell_representatives(*samples, cell);
  double mass = 0;
  for (std::size_t i = 0; i < reps->size(); ++i) {
    mass += reps->mass(i);
    std::vector<CGAL::NLPSS::Neighbor> nb;
    samples->radius_search(reps->point(i), std::sqrt(3.0) * cell, nb);
    EXPECT_FALSE(nb.empty()) << i;
  }
  EXPECT_EQ(mass, double(samples->size()));
  EXPECT_LT(reps->size(), samples->size() / 5);
  Parameters p, over_samples;
  p.coarse_cell = Length::spacings(3.75);
  over_samples.coarse_cell = Length::spacings(0);
  NLPSS a(samples, over_samples), b(samples, p);
  EXPECT_EQ(a.coarse_surface().samples().size(), samples->size());
  EXPECT_LT(b.coarse_surface().samples().size(), samples->size() / 5);
  const double ra = gt.errors(as_points(pts, filtered(a))).rms, rb = gt.errors(as_points(pts, filtered(b))).rms;
  std::printf("coarse surface over %zu cell representatives: RMS %.5g (over the samples: %.5g, %+.2f %%)\n", reps->size(), rb,
              ra, 100 * (rb / ra - 1));
  EXPECT_LT(rb, 1.05 * ra);
  Parameters bad;
  bad.coarse_cell = Length::spacings(-1);
  EXPECT_THROW(NLPSS(samples, bad), CGAL::NLPSS::Invalid_parameter);
}

// S_t0's cells are at least twice the noise where t0 / 7.5 is less (here t0 = 6 s at sigma
// 0.5 %: t0 / 7.5 = 0.8 s, the noise about 0.5 s), with fewer representatives and no loss; a
// given cell side is kept, and clean input keeps t0 / 7.5.
TEST(NLPSS, CoarseCellsAtLeastTwiceTheNoise)
{
  const Mesh mesh = make_shape("dimpled_sphere");
  const Ground_truth gt(mesh);
  const Point_list pts = sample(mesh, 10000, 0.005 * bbox_diagonal(mesh), 11);
  const auto samples = make_samples(pts);
  const double s = samples->average_spacing();
  Parameters automatic, given;
  automatic.t0 = given.t0 = Length::spacings(6);
  given.coarse_cell = Length::spacings(0.8);
  const NLPSS a(samples, automatic), g(samples, given);
  const double noise = a.fallback_scale_selection().prediction_rms;
  EXPECT_GT(2 * noise, 0.8 * s);
  EXPECT_DOUBLE_EQ(a.coarse_cell_side(), 2 * noise);
  EXPECT_DOUBLE_EQ(g.coarse_cell_side(), 0.8 * s);
  EXPECT_LT(a.coarse_surface().samples().size(), g.coarse_surface().samples().size());
  const double ra = gt.errors(as_points(pts, filtered(a))).rms, rg = gt.errors(as_points(pts, filtered(g))).rms;
  std::printf("cells of %.3g s: %zu representatives, RMS %.5g; of 0.8 s: %zu, RMS %.5g (%+.2f %%)\n", a.coarse_cell_side() / s,
              a.coarse_surface().samples().size(), ra, g.coarse_surface().samples().size(), rg, 100 * (ra / rg - 1));
  EXPECT_LT(ra, 1.02 * rg);
  Parameters none = automatic;
  none.coarse_cell = Length::spacings(0);
  EXPECT_EQ(NLPSS(samples, none).coarse_cell_side(), 0.0);
  const auto clean = make_samples(sample(mesh, 10000, 0.0, 11));
  const NLPSS c(clean, automatic);
  EXPECT_DOUBLE_EQ(c.coarse_cell_side(), 6 * clean->average_spacing() / 7.5);
}

// Where S_t1 is fitted over cells, they are at least 1.5 times the noise, and h stays what it
// is over the cells of S_t1's proportion (coarse_cell given: no widening, the same S_t0).
TEST(NLPSS, FineCellsAtLeastOneAndAHalfTimesTheNoise)
{
  const Mesh mesh = make_shape("dimpled_sphere");
  const Ground_truth gt(mesh);
  const Point_list pts = sample(mesh, 10000, 0.015 * bbox_diagonal(mesh), 13);
  const auto samples = make_samples(pts);
  Parameters automatic, given;
  automatic.t0 = given.t0 = Length::spacings(30);
  automatic.t1 = given.t1 = Length::spacings(5);
  given.coarse_cell = Length::spacings(4);  // t0 / 7.5
  const NLPSS a(samples, automatic), g(samples, given);
  const double noise = a.fallback_scale_selection().prediction_rms;
  ASSERT_LT(2 * noise, a.t0() / 7.5);  // S_t0 is not widened: the two differ in S_t1 only
  EXPECT_DOUBLE_EQ(a.coarse_cell_side(), g.coarse_cell_side());
  EXPECT_DOUBLE_EQ(a.t1(), g.t1());
  ASSERT_LT(4 * g.fine_surface().samples().size(), 3 * samples->size());  // S_t1 over cells
  ASSERT_LT(2 * a.t1() / 7.5, 1.5 * noise);                                 // which are widened
  EXPECT_LT(a.fine_surface().samples().size(), g.fine_surface().samples().size());
  EXPECT_DOUBLE_EQ(a.h(), g.h());
  const double ra = gt.errors(as_points(pts, filtered(a))).rms, rg = gt.errors(as_points(pts, filtered(g))).rms;
  std::printf("noise %.3g s; S_t1 over %zu representatives, RMS %.5g; over %zu, RMS %.5g (%+.2f %%)\n",
              noise / samples->average_spacing(), a.fine_surface().samples().size(), ra,
              g.fine_surface().samples().size(), rg, 100 * (ra / rg - 1));
  EXPECT_LT(ra, 1.02 * rg);
}

// Leaving sample i out of a fit over cell representatives (its cell downdated) is the fit over
// the representatives of the samples without i.
TEST(NLPSS, CellDowndateIsTheFitWithoutTheSample)
{
  const Mesh mesh = make_shape("dimpled_sphere");
  const Point_list pts = sample(mesh, 10000, 0.005 * bbox_diagonal(mesh), 5);
  const auto samples = make_samples(pts);
  const double s = samples->average_spacing(), cell = 3.75 * s, t = 15 * s;
  std::vector<std::uint32_t> cell_of;
  std::vector<CGAL::NLPSS::Vector3> normal_sums;
  const auto reps = CGAL::PSS_sample_set_3::cell_representatives(*samples, cell, &cell_of, &normal_sums);
  ASSERT_EQ(cell_of.size(), samples->size());
  ASSERT_EQ(normal_sums.size(), reps->size());
  // Six samples spread over the set, and one alone in its cell (left out, the cell is empty),
  // not on the bounding box's minimum (the cells' origin would move).
  auto inside = [&](std::size_t i) { return ((samples->point(i) - samples->bbox_min()).array() > 0).all(); };
  std::vector<std::size_t> chosen;
  for (std::size_t i = 0; i < samples->size() && chosen.size() < 6; i += 997)
    if (inside(i)) chosen.push_back(i);
  for (std::size_t i = 0; i < samples->size(); ++i)
    if (reps->mass(cell_of[i]) == 1 && inside(i)) {
      chosen.push_back(i);
      break;
    }
  int tested = 0, emptied = 0;
  for (const std::size_t i : chosen) {
    const CGAL::NLPSS::Vector3 p = samples->point(i);
    Point_list rest = pts;
    rest.erase(rest.begin() + std::ptrdiff_t(i));
    const auto without = CGAL::PSS_sample_set_3::cell_representatives(*make_samples(rest), cell);
    emptied += reps->mass(cell_of[i]) == 1;
    const CGAL::APSS_surface_3<K> over_rest(without, Length::absolute(t)), over_all(reps, Length::absolute(t));
    for (double a : {0.0, 2.0, -3.0}) {
      const CGAL::NLPSS::Vector3 x = p + a * s * samples->normal(i);
      const auto e = over_rest.project(x), with_i = over_all.project(x);
      // With the sample in its cell the fit moves measurably (the test can tell).
      EXPECT_GT((e.point - with_i.point).norm(), 1e-7 * s) << i;
      const CGAL::NLPSS::internal::Cell_downdate_context down(
          CGAL::NLPSS::internal::cell_without(*reps, cell_of[i], normal_sums[cell_of[i]], p, samples->normal(i)));
      const auto d = over_all.project(x);
      EXPECT_LT((e.point - d.point).norm(), 1e-9 * s) << i;
      EXPECT_LT((e.normal - d.normal).norm(), 1e-9) << i;
    }
    ++tested;
  }
  EXPECT_EQ(tested, 7);
  EXPECT_GE(emptied, 1);
  std::printf("cell downdate: %d samples, %d in cells of one sample\n", tested, emptied);

  // The downdates of two sets at once (S_t0's and S_t1's cells): each applies to the fits over
  // its own set only.
  const double cell2 = 1.5 * s, t2 = 6 * s;
  std::vector<std::uint32_t> cell_of2;
  std::vector<CGAL::NLPSS::Vector3> normal_sums2;
  const auto reps2 = CGAL::PSS_sample_set_3::cell_representatives(*samples, cell2, &cell_of2, &normal_sums2);
  const std::size_t i = chosen.front();
  Point_list rest = pts;
  rest.erase(rest.begin() + std::ptrdiff_t(i));
  const auto rest_samples = make_samples(rest);
  const CGAL::APSS_surface_3<K> a1(reps, Length::absolute(t)), a2(reps2, Length::absolute(t2)),
      r1(CGAL::PSS_sample_set_3::cell_representatives(*rest_samples, cell), Length::absolute(t)),
      r2(CGAL::PSS_sample_set_3::cell_representatives(*rest_samples, cell2), Length::absolute(t2));
  const CGAL::NLPSS::Vector3 p = samples->point(i), n = samples->normal(i), x = p + s * n;
  EXPECT_GT((a2.project(x).point - r2.project(x).point).norm(), 1e-7 * s);
  const CGAL::NLPSS::internal::Cell_downdate_context d1(
      CGAL::NLPSS::internal::cell_without(*reps, cell_of[i], normal_sums[cell_of[i]], p, n));
  const CGAL::NLPSS::internal::Cell_downdate_context d2(
      CGAL::NLPSS::internal::cell_without(*reps2, cell_of2[i], normal_sums2[cell_of2[i]], p, n));
  EXPECT_LT((a1.project(x).point - r1.project(x).point).norm(), 1e-9 * s);
  EXPECT_LT((a2.project(x).point - r2.project(x).point).norm(), 1e-9 * s);
}

// S_t1 over cell representatives where its cells (t1 / 3.75) make the fits a quarter lighter:
// at t1 = 9 s on noisy input, not at 3 s; the result still gains what the larger t1 gains.
TEST(NLPSS, FineSurfaceOverCellsWhereT1SpansManySpacings)
{
  const Mesh mesh = make_shape("dimpled_sphere");
  const Ground_truth gt(mesh);
  const Point_list pts = sample(mesh, 20000, 0.01 * bbox_diagonal(mesh), 9);
  const auto samples = make_samples(pts);
  auto run = [&](double t1, std::size_t& fine_size) {
    Parameters prm;
    prm.t1 = Length::spacings(t1);
    const NLPSS s(samples, prm);
    fine_size = s.fine_surface().samples().size();
    double mass = 0;
    for (std::size_t j = 0; j < fine_size; ++j) mass += s.fine_surface().samples().mass(j);
    EXPECT_EQ(mass, double(samples->size()));
    return gt.errors(as_points(pts, filtered(s))).rms;
  };
  std::size_t at9 = 0, at3 = 0;
  const double e9 = run(9, at9), e3 = run(3, at3);
  std::printf("sigma 1 %%: t1 = 9 s over %zu cells RMS %.5g; t1 = 3 s over %zu samples RMS %.5g\n", at9, e9, at3, e3);
  EXPECT_LE(4 * at9, 3 * samples->size());
  EXPECT_EQ(at3, samples->size());
  EXPECT_LT(e9, 0.9 * e3);
}

TEST(NLPSS, RejectsBadParameters)
{
  const Point_list pts = sample(make_shape("sphere"), 500, 0.0, 1, Normals::exact);
  const auto s = make_samples(pts);
  using CGAL::NLPSS::Invalid_parameter;
  Parameters p;
  p.t1 = p.t0;
  EXPECT_THROW(NLPSS(s, p), Invalid_parameter);
  p = Parameters(); p.h = 0.0;
  EXPECT_THROW(NLPSS(s, p), Invalid_parameter);
  p = Parameters(); p.h = -1.0;
  EXPECT_THROW(NLPSS(s, p), Invalid_parameter);
  p = Parameters(); p.patch_resolution = 0;
  EXPECT_THROW(NLPSS(s, p), Invalid_parameter);
  p = Parameters(); p.patch_size = Length::spacings(0);
  EXPECT_THROW(NLPSS(s, p), Invalid_parameter);
  p = Parameters(); p.alpha = -1;
  EXPECT_THROW(NLPSS(s, p), Invalid_parameter);
  p = Parameters(); p.passes = 0;
  EXPECT_THROW(NLPSS(s, p), Invalid_parameter);
  p = Parameters(); p.passes = 9;
  EXPECT_THROW(NLPSS(s, p), Invalid_parameter);
  p = Parameters(); p.t0 = Length::absolute(std::nan(""));
  EXPECT_THROW(NLPSS(s, p), Invalid_parameter);
  Point_list few(pts.begin(), pts.begin() + 5);
  EXPECT_THROW(CGAL::nlpss_smooth_point_set<CGAL::Parallel_tag>(few, Parameters(), np()), CGAL::NLPSS::Invalid_point_set);
}

TEST(NLPSS, CancellationLeavesInputUnchanged)
{
  const Point_list pts = sample(make_shape("sphere"), 3000, 0.01, 2);
  Point_list p = pts;
  EXPECT_FALSE(CGAL::nlpss_smooth_point_set<CGAL::Parallel_tag>(p, Parameters(), np().callback([](double f) { return f < 0.2; })));
  EXPECT_EQ(p, pts);
  EXPECT_FALSE(CGAL::nlpss_smooth_point_set<CGAL::Parallel_tag>(p, Parameters(), np().callback([](double f) { return f < 0.7; })));
  EXPECT_EQ(p, pts);
  Parameters two;  // cancelled in the second pass
  two.passes = 2;
  EXPECT_FALSE(CGAL::nlpss_smooth_point_set<CGAL::Parallel_tag>(p, two, np().callback([](double f) { return f < 0.8; })));
  EXPECT_EQ(p, pts);
}

TEST(NLPSS, StageCallbacksShareTheBarByPredictedCost)
{
  std::vector<double> seen;
  const CGAL::NLPSS::internal::Callback record = [&](double f) { seen.push_back(f); return true; };
  const CGAL::NLPSS::internal::Stage_callbacks stage(record, {1, 3, 0, -2, 4});
  EXPECT_DOUBLE_EQ(stage.begin(0), 0);
  EXPECT_DOUBLE_EQ(stage.end(0), 0.125);
  EXPECT_DOUBLE_EQ(stage.end(1), 0.5);
  EXPECT_DOUBLE_EQ(stage.end(2), 0.5);  // a free stage (and a negative prediction) takes no share
  EXPECT_DOUBLE_EQ(stage.end(3), 0.5);
  EXPECT_DOUBLE_EQ(stage.end(4), 1);
  ASSERT_TRUE(stage[1](0.5));
  ASSERT_TRUE(stage.done(4));
  EXPECT_EQ(seen, (std::vector<double>{0.3125, 1.0}));
  const CGAL::NLPSS::internal::Stage_callbacks none(CGAL::NLPSS::internal::Callback(), {0, 0});
  EXPECT_TRUE(none.done(1));
  EXPECT_DOUBLE_EQ(none.end(0), 0.5);  // no cost predicted: equal shares
}

// Every free function that builds its own operator reports one bar: non-decreasing fractions
// in [0, 1], 1 once, at the end (the outlier removal used to run its scores over the whole
// bar again after the construction).
TEST(NLPSS, ProgressIsOneNonDecreasingBar)
{
  const Point_list pts = sample(make_shape("sphere"), 3000, 0.01, 2);
  auto check = [](const std::vector<double>& f, const char* what) {
    ASSERT_GT(f.size(), 10u) << what;
    EXPECT_LT(f.front(), 0.9) << what;  // reported from within the scale selection, not only after it
    EXPECT_TRUE(std::is_sorted(f.begin(), f.end())) << what;
    EXPECT_EQ(f.back(), 1.0) << what;
    EXPECT_EQ(std::count(f.begin(), f.end(), 1.0), 1) << what;
    EXPECT_GE(f.front(), 0.0) << what;
  };
  std::vector<double> f;
  auto record = [&f](double x) { f.push_back(x); return true; };
  Point_list p = pts;
  ASSERT_TRUE(CGAL::nlpss_smooth_point_set<CGAL::Parallel_tag>(p, Parameters(), np().callback(record)));
  check(f, "smooth");
  f.clear();
  p = pts;
  ASSERT_TRUE(CGAL::nlpss_enhance_point_set<CGAL::Parallel_tag>(p, Parameters(), 2.0, np().callback(record)));
  check(f, "enhance");
  f.clear();
  p = pts;
  EXPECT_NE(CGAL::nlpss_remove_outliers<CGAL::Parallel_tag>(p, Parameters(), np().callback(record)), p.end());
  check(f, "remove_outliers");
  f.clear();
  p = pts;
  Parameters two;
  two.passes = 2;
  ASSERT_TRUE(CGAL::nlpss_smooth_point_set<CGAL::Parallel_tag>(p, two, np().callback(record)));
  check(f, "smooth, two passes");
  // The first pass ends well inside the bar: the second has its own share.
  EXPECT_TRUE(std::any_of(f.begin(), f.end(), [](double x) { return x > 0.4 && x < 0.7; }));
}

// Accuracy against ground truth: regression guards on the ratio to the best local APSS.
struct Accuracy_case { const char* shape; std::size_t n; double sigma; double max_ratio; };

class NLPSS_accuracy : public ::testing::TestWithParam<Accuracy_case> {};

TEST_P(NLPSS_accuracy, AgainstBestLocalAPSS)
{
  const Accuracy_case c = GetParam();
  const Mesh mesh = make_shape(c.shape);
  const Ground_truth gt(mesh);
  const Point_list pts = sample(mesh, c.n, c.sigma * bbox_diagonal(mesh), 21);
  const auto samples = make_samples(pts);
  double best_t = 0, best_deg = 0;
  const double best = best_apss_rms(samples, pts, gt, best_t, &best_deg);
  const double paper = gt.errors(as_points(pts, filtered(NLPSS(samples, Parameters::paper())))).rms;
  const NLPSS s(samples, Parameters());
  Point_list out = pts, base = pts;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto r = s.project_sample(i);
    out[i] = {Point(r.point.x(), r.point.y(), r.point.z()), Vector(r.normal.x(), r.normal.y(), r.normal.z())};
    const Vector3 n = s.base_normal(i);
    base[i] = {out[i].first, Vector(n.x(), n.y(), n.z())};
  }
  const double dflt = gt.errors(out).rms, deg = mean_normal_error(gt, out), base_deg = mean_normal_error(gt, base);
  std::printf("%s N=%zu sigma=%.2f%%: noisy %.5g | best APSS (t=%gs) %.5g, %.2f deg | NLPSS paper %.5g (%.3fx) | NLPSS default %.5g (%.3fx), "
              "%.2f deg (n^t0: %.2f deg)\n",
              c.shape, c.n, 100 * c.sigma, gt.errors(pts).rms, best_t, best, best_deg, paper, paper / best, dflt, dflt / best, deg,
              base_deg);
  EXPECT_LT(dflt / best, c.max_ratio);
  // The normals of the result surface are as good as the best APSS's (the automatic-scale
  // issue's goal 5) and better than those of the base S_t0.
  EXPECT_LT(deg, best_deg);
  EXPECT_LT(deg, base_deg);
}

INSTANTIATE_TEST_SUITE_P(Shapes, NLPSS_accuracy,
                         // Guards a few percent above the measured ratios (0.92, 0.97, 1.18; user manual, Parameter Study).
                         ::testing::Values(Accuracy_case{"dimpled_sphere", 20000, 0.005, 0.97},
                                           Accuracy_case{"ridged_torus", 20000, 0.005, 1.02},
                                           Accuracy_case{"bumpy_sphere", 20000, 0.01, 1.25}),
                         [](const ::testing::TestParamInfo<Accuracy_case>& i) {  // e.g. ridged_torus_sigma_0_50pct
                           char b[64];
                           std::snprintf(b, sizeof b, "%s_sigma_%.2fpct", i.param.shape, 100 * i.param.sigma);
                           std::string s = b;
                           std::replace(s.begin(), s.end(), '.', '_');
                           return s;
                         });

TEST(NLPSS, SmoothBlobBoilsDownToLocalModel)
{
  const Mesh mesh = make_shape("blob");
  const Ground_truth gt(mesh);
  const Point_list pts = sample(mesh, 15000, 0.005 * bbox_diagonal(mesh), 31);
  const auto samples = make_samples(pts);
  NLPSS s(samples, Parameters());
  Point_list a = pts;
  CGAL::project_onto_point_set_surface<CGAL::Parallel_tag>(a, s.coarse_surface(), np());
  const double apss = gt.errors(a).rms, nl = gt.errors(as_points(pts, filtered(s))).rms;
  std::printf("blob: APSS at t0 %.5g, NLPSS %.5g (%.3fx)\n", apss, nl, nl / apss);
  // The target is 1.02 x. Measured 1.11 x when this test was written (user manual,
  // Parameter Study: where every patch is similar the non-local mean averages displacements
  // over the whole surface), 0.996 x at 7d0c79b (doc/benchmarks.md, twenty-seventh run). This
  // guards that level, with a margin for other compilers.
  EXPECT_LT(nl, 1.03 * apss);
}

// The passes after the first run over the given positions with the previous pass's result
// normals (Parameters::passes); the user's samples keep theirs. On the smooth blob at 15k
// samples two passes measured 0.73 x the RMS of one (on the relief shapes at 10-20k they lose:
// the user manual, "Passes over the Result Normals").
TEST(NLPSS, SecondPassOverTheResultNormalsImprovesANoisyShape)
{
  const Mesh mesh = make_shape("blob");
  const Ground_truth gt(mesh);
  const Point_list pts = sample(mesh, 15000, 0.005 * bbox_diagonal(mesh), 17);
  const auto samples = make_samples(pts);
  Parameters two;
  two.passes = 2;
  const NLPSS a(samples, Parameters()), b(samples, two);
  EXPECT_EQ(&b.samples(), samples.get());
  EXPECT_EQ(&a.last_pass_samples(), samples.get());
  ASSERT_EQ(b.last_pass_samples().size(), samples->size());
  for (std::size_t i = 0; i < samples->size(); i += 7) {
    EXPECT_EQ(b.last_pass_samples().point(i), samples->point(i));
    EXPECT_LT((b.last_pass_samples().normal(i) - a.project_sample(i).normal).norm(), 1e-12);
  }
  EXPECT_EQ(b.fallback_scale_selection().scale, a.fallback_scale_selection().scale);  // kept
  auto result = [&](const NLPSS& s) {
    Point_list p = pts;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const auto r = s.project_sample(i);
      p[i] = {Point(r.point.x(), r.point.y(), r.point.z()), Vector(r.normal.x(), r.normal.y(), r.normal.z())};
    }
    return p;
  };
  const Point_list ra = result(a), rb = result(b);
  const double ea = gt.errors(ra).rms, eb = gt.errors(rb).rms, na = mean_normal_error(gt, ra), nb = mean_normal_error(gt, rb);
  std::printf("blob, sigma 0.5 %%: one pass RMS %.5g, normals %.3f deg; two passes RMS %.5g (%.3f x), normals %.3f deg\n",
              ea, na, eb, eb / ea, nb);
  EXPECT_LT(eb, 0.85 * ea);
  EXPECT_LT(nb, na);
  // The result normals are oriented like the samples' (here like the truth's outward normals).
  for (const Point_list* r : {&ra, &rb}) {
    std::size_t against = 0;
    for (const auto& p : *r) against += p.second * gt.distance_and_normal(p.first).second < 0;
    EXPECT_EQ(against, 0u);
  }
}
