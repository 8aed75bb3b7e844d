// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Ground-truth tests of the five local point set surface models.
#include <CGAL/APSS_surface_3.h>
#include <CGAL/HPSS_surface_3.h>
#include <CGAL/IMLS_surface_3.h>
#include <CGAL/RIMLS_surface_3.h>
#include <CGAL/SPSS_surface_3.h>
#include <CGAL/point_set_surface_projection.h>
#include <CGAL/NLPSS/Scale_selection.h>
#include <CGAL/Point_set_3.h>

#include <gtest/gtest.h>
#include <nlpss_test_shapes.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <vector>

using namespace nlpss_test;
using CGAL::NLPSS::Length;
using CGAL::NLPSS::Vector3;
using Samples = std::shared_ptr<const CGAL::PSS_sample_set_3>;

namespace {

Samples make_samples(const Point_list& pts) { return std::make_shared<const CGAL::PSS_sample_set_3>(pts, np()); }

Vector3 v3(const Point& p) { return Vector3(p.x(), p.y(), p.z()); }

// Exact samples of a sphere of radius R (Fibonacci lattice, exact normals).
Point_list sphere_samples(double R, int n, const Vector& c = Vector(0, 0, 0))
{
  Point_list out;
  for (const auto& d : fibonacci_directions(n)) out.emplace_back(CGAL::ORIGIN + c + R * d, d);
  return out;
}

template <class Model>
double rms_after_projection(const Model& m, const Point_list& pts, const Ground_truth& gt)
{
  Point_list p = pts;
  CGAL::project_onto_point_set_surface<CGAL::Parallel_tag>(p, m, np());
  return gt.errors(p).rms;
}

} // namespace

TEST(APSS, ReproducesSphereToMachinePrecision)
{
  for (double R : {1e-3, 1e-1, 1.0, 1e2, 1e3}) {
    const Vector c(3 * R, -R, 0.5 * R);  // off-origin: the local frame must handle it
    const auto samples = make_samples(sphere_samples(R, 3000, c));
    CGAL::APSS_surface_3<K> apss(samples, Length::spacings(4));
    Rng rng(7);
    double worst = 0;
    for (int i = 0; i < 200; ++i) {
      Vector3 d(rng.gaussian(), rng.gaussian(), rng.gaussian());
      d.normalize();
      const Vector3 x = v3(CGAL::ORIGIN + c) + R * (1 + 0.05 * (rng.uniform() - 0.5)) * d;
      const auto pr = apss.project(x);
      ASSERT_TRUE(pr.converged());
      worst = (std::max)(worst, std::abs((pr.point - v3(CGAL::ORIGIN + c)).norm() - R) / R);
      // f(x) is the signed distance to the sphere.
      const double f = apss.evaluate(x).value;
      EXPECT_NEAR(f, (x - v3(CGAL::ORIGIN + c)).norm() - R, 1e-9 * R);
    }
    std::printf("APSS sphere R=%g: max relative radius error %.3g\n", R, worst);
    EXPECT_LT(worst, 1e-9);
  }
}

template <class Model>
void check_plane_reproduction(const char* name)
{
  Point_list pts;
  Rng rng(3);
  for (int i = 0; i < 2000; ++i)
    pts.emplace_back(Point(4 * rng.uniform() - 2, 4 * rng.uniform() - 2, 0.5), Vector(0, 0, 1));
  const auto samples = make_samples(pts);
  Model m(samples, Length::spacings(4));
  double worst = 0, worst_n = 0;
  for (int i = 0; i < 200; ++i) {
    const Vector3 x(2 * rng.uniform() - 1, 2 * rng.uniform() - 1, 0.5 + 0.2 * (rng.uniform() - 0.5));
    const auto pr = m.project(x);
    worst = (std::max)(worst, std::abs(pr.point.z() - 0.5));
    worst_n = (std::max)(worst_n, (pr.normal - Vector3::UnitZ()).norm());
    EXPECT_NEAR(pr.point.x(), x.x(), 1e-12);
    EXPECT_NEAR(m.evaluate(x).value, x.z() - 0.5, 1e-12);
  }
  std::printf("%s plane: max |z - z0| %.3g, max normal error %.3g\n", name, worst, worst_n);
  EXPECT_LT(worst, 1e-12);
  EXPECT_LT(worst_n, 1e-12);
}

TEST(AllModels, ReproducePlaneExactly)
{
  check_plane_reproduction<CGAL::SPSS_surface_3<K>>("SPSS");
  check_plane_reproduction<CGAL::IMLS_surface_3<K>>("IMLS");
  check_plane_reproduction<CGAL::APSS_surface_3<K>>("APSS");
  check_plane_reproduction<CGAL::RIMLS_surface_3<K>>("RIMLS");
  check_plane_reproduction<CGAL::HPSS_surface_3<K>>("HPSS");
}

struct Noisy_case
{
  Mesh mesh;
  Ground_truth gt;
  Point_list pts;
  Samples samples;
  double noisy_rms;
  explicit Noisy_case(const std::string& shape, std::size_t n = 20000)
    : mesh(make_shape(shape)), gt(mesh)
  {
    pts = sample(mesh, n, 0.005 * bbox_diagonal(mesh), 11);
    samples = make_samples(pts);
    noisy_rms = gt.errors(pts).rms;
  }
};

TEST(AllModels, DenoiseNoisySphereAndTorus)
{
  for (const char* shape : {"sphere", "torus"}) {
    Noisy_case c(shape);
    for (double t : {4.0, 8.0}) {
      const Length L = Length::spacings(t);
      const double spss = rms_after_projection(CGAL::SPSS_surface_3<K>(c.samples, L), c.pts, c.gt);
      const double imls = rms_after_projection(CGAL::IMLS_surface_3<K>(c.samples, L), c.pts, c.gt);
      const double apss = rms_after_projection(CGAL::APSS_surface_3<K>(c.samples, L), c.pts, c.gt);
      const double rimls = rms_after_projection(CGAL::RIMLS_surface_3<K>(c.samples, L), c.pts, c.gt);
      std::printf("%s t=%gs noisy RMS %.4g | reduction: SPSS %.2fx IMLS %.2fx APSS %.2fx RIMLS %.2fx\n", shape, t,
                  c.noisy_rms, c.noisy_rms / spss, c.noisy_rms / imls, c.noisy_rms / apss, c.noisy_rms / rimls);
      EXPECT_LT(spss, c.noisy_rms / 2);
      EXPECT_LT(imls, c.noisy_rms / 2);
      EXPECT_LT(apss, c.noisy_rms / 2);
      EXPECT_LT(rimls, c.noisy_rms / 2);
    }
  }
}

// The local models' automatic scale (select_local_scale): on a shape with relief as good as
// the best scale of a sweep (the automatic-scale issue's goal: within 3 %), and the largest
// scales on a sphere, which APSS fits without bias at any scale.
TEST(AllModels, LocalScaleIsCrossValidated)
{
  const Mesh mesh = make_shape("dimpled_sphere");
  const Ground_truth gt(mesh);
  const Point_list pts = sample(mesh, 20000, 0.005 * bbox_diagonal(mesh), 4);
  const Samples samples = make_samples(pts);
  const double sp = samples->average_spacing();
  auto check = [&](const char* name, auto model) {
    double best = 1e300, best_t = 0;
    for (double t : {4, 5, 6, 7, 8, 10, 12}) {  // the best is 7-8 s for both models
      const double e = rms_after_projection(model.at_scale(Length::spacings(t)), pts, gt);
      if (e < best) { best = e; best_t = t; }
    }
    const CGAL::NLPSS::Scale_selection sel = CGAL::NLPSS::select_local_scale<CGAL::Parallel_tag>(model);
    EXPECT_TRUE(sel.automatic);
    EXPECT_GE(sel.queries, 3000u);
    // The second pass's candidates: those of 2 to 32 spacings in ratio sqrt 2 within a factor 2
    // of the first choice (3 to 5 of them), the choice among them.
    ASSERT_GE(sel.scores.size(), 3u);
    ASSERT_LE(sel.scores.size(), 5u);
    for (std::size_t k = 1; k < sel.scores.size(); ++k)
      EXPECT_NEAR(sel.scores[k].scale / sel.scores[k - 1].scale, std::sqrt(2.0), 1e-9);
    EXPECT_GE(sel.scores.front().scale, 2 * sp * (1 - 1e-12));
    EXPECT_LE(sel.scores.back().scale, 32 * sp * (1 + 1e-9));
    EXPECT_GE(sel.scale, sel.scores.front().scale);
    EXPECT_LE(sel.scale, sel.scores.back().scale);
    // The sample's weight in its own fit falls as the fits widen (about 1 / t^2).
    for (std::size_t k = 0; k < sel.scores.size(); ++k) {
      EXPECT_GT(sel.scores[k].self_influence, 0.0);
      EXPECT_LT(sel.scores[k].self_influence, 0.5);
      if (k > 0) EXPECT_LT(sel.scores[k].self_influence, sel.scores[k - 1].self_influence);
    }
    const double e = rms_after_projection(model.at_scale(Length::absolute(sel.scale)), pts, gt);
    std::printf("%s: automatic t %.3g s RMS %.5g, best of the sweep t %g s RMS %.5g (%.3fx)\n", name, sel.scale / sp, e,
                best_t, best, e / best);
    EXPECT_LT(e, 1.03 * best) << name;
  };
  check("APSS", CGAL::APSS_surface_3<K>(samples, Length::spacings(1)));
  check("RIMLS", CGAL::RIMLS_surface_3<K>(samples, Length::spacings(1)));
}

// Thin parts (CGAL's elephant, 20 000 samples at sigma 1 %): footprints on the model at
// 22 s blur the trunk and the legs, and one pass chose 3.7 s (1.7x the RMS of the best
// scale, 7 s); the second pass, over footprints at twice the first choice (within 11-22 s),
// chooses within 3 % of the best.
TEST(AllModels, LocalScaleSecondPassHoldsOnThinParts)
{
  Mesh mesh;
  if (!load_mesh(std::string(NLPSS_SHARED_DATA) + "/cgal/meshes/elephant.off", mesh)) GTEST_SKIP() << "no elephant.off";
  const Ground_truth gt(mesh);
  const Point_list pts = sample(mesh, 20000, 0.01 * bbox_diagonal(mesh), 1);
  const Samples samples = make_samples(pts);
  const double sp = samples->average_spacing();
  const CGAL::APSS_surface_3<K> apss(samples, Length::spacings(1));
  double best = 1e300, best_t = 0;
  for (double t : {5, 6, 7, 8, 10}) {
    const double e = rms_after_projection(apss.at_scale(Length::spacings(t)), pts, gt);
    if (e < best) { best = e; best_t = t; }
  }
  const CGAL::NLPSS::Scale_selection sel = CGAL::NLPSS::select_local_scale<CGAL::Parallel_tag>(apss);
  const double e = rms_after_projection(apss.at_scale(Length::absolute(sel.scale)), pts, gt);
  std::printf("elephant 1 %%: automatic t %.3g s (footprints at %.3g s) RMS %.5g, best of the sweep t %g s RMS %.5g (%.3fx)\n",
              sel.scale / sp, sel.pilot_scale / sp, e, best_t, best, e / best);
  EXPECT_GE(sel.pilot_scale, 11 * sp * (1 - 1e-12));
  EXPECT_LE(sel.pilot_scale, 22 * sp * (1 + 1e-12));
  EXPECT_LT(e, 1.03 * best);
}

// The large candidates are scored over cell representatives (t / 7.5, at least 2 spacings):
// their scores and the samples' weights in their own fits must be those of the fits over the
// samples, the query left out of its cell and its neighbours' normals changed without it.
TEST(AllModels, LocalScaleScoresOverCellsMatchTheSamples)
{
  namespace I = CGAL::NLPSS::internal;
  const Mesh mesh = make_shape("blob");
  const Point_list pts = sample(mesh, 20000, 0.005 * bbox_diagonal(mesh), 7);
  const Samples samples = make_samples(pts);
  const CGAL::PSS_sample_set_3& S = *samples;
  const double sp = S.average_spacing();
  const CGAL::APSS_surface_3<K> apss(samples, Length::spacings(1));
  I::Independent_normals normals;
  normals.build<CGAL::Parallel_tag>(S, 18);
  const std::vector<std::size_t> q = I::spread_samples(S, 3000);
  const auto left_out = normals.without_each<CGAL::Parallel_tag>(q);
  const auto pilot = I::pilot_surface(apss, 22 * sp);
  std::vector<Vector3> base(q.size()), base_n(q.size());
  for (std::size_t a = 0; a < q.size(); ++a) {
    const CGAL::NLPSS::PSS_projection c = pilot.project(S.point(q[a]));
    base[a] = c.point;
    base_n[a] = c.normal;
  }
  const std::vector<double> t = {16 * sp, 22.6 * sp, 32 * sp};
  const auto cells = I::select_scale<CGAL::Parallel_tag>(apss, t, q, base, base_n, normals, left_out, {}, true);
  const auto over_samples = I::select_scale<CGAL::Parallel_tag>(apss, t, q, base, base_n, normals, left_out, {}, true, 1e300);
  ASSERT_EQ(cells.scores.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    const auto &c = cells.scores[k], &s = over_samples.scores[k];
    std::printf("t %.3g s: cv rms %.6g over cells, %.6g over the samples; self-influence %.4g / %.4g\n", c.scale / sp,
                c.cv_rms, s.cv_rms, c.self_influence, s.self_influence);
    EXPECT_NEAR(c.cv_rms / s.cv_rms, 1.0, 1e-3);
    EXPECT_GT(s.self_influence, 0.0);
    EXPECT_NEAR(c.self_influence / s.self_influence, 1.0, 0.25);
  }
}

// The scores over cells on degenerate input: a noise-free plane whose samples are all
// tripled (every normal equal, no curvature to correct, cells with duplicates): the large
// candidates, scored over cells, predict every left-out sample exactly.
TEST(AllModels, LocalScaleScoresOverCellsOnADuplicatedPlane)
{
  namespace I = CGAL::NLPSS::internal;
  Point_list pts;
  for (int i = 0; i < 90; ++i)
    for (int j = 0; j < 90; ++j)
      for (int k = 0; k < 3; ++k) pts.emplace_back(Point(0.01 * i, 0.01 * j, 0), Vector(0, 0, 1));
  const Samples samples = make_samples(pts);
  const CGAL::PSS_sample_set_3& S = *samples;
  const double sp = S.average_spacing();
  const CGAL::APSS_surface_3<K> apss(samples, Length::spacings(1));
  I::Independent_normals normals;
  normals.build<CGAL::Sequential_tag>(S, 18);
  const std::vector<std::size_t> q = I::spread_samples(S, 500);
  const auto left_out = normals.without_each<CGAL::Sequential_tag>(q);
  std::vector<Vector3> base(q.size()), base_n(q.size(), Vector3::UnitZ());
  for (std::size_t a = 0; a < q.size(); ++a) base[a] = S.point(q[a]);
  const std::vector<double> t = {16 * sp, 32 * sp};
  // The path taken: cells of the 16 s candidate, their moved means still on the plane.
  const I::Score_cells cells(S, normals.normals(), t[0] / 7.5);
  ASSERT_TRUE(cells.reps);
  for (std::size_t c = 0; c < cells.reps->size(); ++c) EXPECT_LT(std::abs(cells.reps->point(c).z()), 1e-12);
  const auto sel = I::select_scale<CGAL::Sequential_tag>(apss, t, q, base, base_n, normals, left_out, {}, true);
  ASSERT_EQ(sel.scores.size(), 2u);
  for (const auto& sc : sel.scores) {
    EXPECT_TRUE(std::isfinite(sc.cv_rms) && std::isfinite(sc.self_influence));
    EXPECT_LT(sc.cv_rms, 1e-9);
  }
}

// The selection on a smooth shape, and its checks of the candidates (cheap: also run under
// the sanitizers, which skip the sweep above).
TEST(AllModels, LocalScaleSelectionPrefersLargeScalesOnASphereAndChecksCandidates)
{
  Noisy_case c("sphere");
  const CGAL::APSS_surface_3<K> apss(c.samples, Length::spacings(1));
  const double chosen = CGAL::NLPSS::select_local_scale<CGAL::Sequential_tag>(apss).scale / c.samples->average_spacing();
  std::printf("noisy sphere: automatic APSS scale %.3g s\n", chosen);
  EXPECT_GE(chosen, 16.0);
  EXPECT_THROW(CGAL::NLPSS::select_local_scale<CGAL::Sequential_tag>(apss, {1.0, -1.0}), CGAL::NLPSS::Invalid_parameter);
  EXPECT_THROW(CGAL::NLPSS::select_local_scale<CGAL::Sequential_tag>(apss, {std::nan("")}), CGAL::NLPSS::Invalid_parameter);
  const auto given = CGAL::NLPSS::select_local_scale<CGAL::Sequential_tag>(apss, {0.1});
  EXPECT_FALSE(given.automatic);
  EXPECT_EQ(given.scale, 0.1);
}

// The selection reports its progress (increasing, ending at 1) and stops when the callback
// says so, by Operation_cancelled, in either stage it is asked in.
TEST(AllModels, LocalScaleSelectionReportsProgressAndCanBeCancelled)
{
  Noisy_case c("sphere", 3000);
  const CGAL::APSS_surface_3<K> apss(c.samples, Length::spacings(1));
  std::vector<double> seen;
  const auto sel = CGAL::NLPSS::select_local_scale<CGAL::Parallel_tag>(apss, {}, 1000, [&](double f) {
    seen.push_back(f);
    return true;
  });
  EXPECT_TRUE(sel.automatic);
  ASSERT_GT(seen.size(), 10u);
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
  EXPECT_GT(seen.front(), 0.0);
  EXPECT_DOUBLE_EQ(seen.back(), 1.0);
  for (const double stop_at : {0.05, 0.3, 0.9}) {
    std::size_t calls_after = 0;
    bool stopped = false;
    EXPECT_THROW(CGAL::NLPSS::select_local_scale<CGAL::Parallel_tag>(apss, {}, 1000, [&](double f) {
      if (stopped) ++calls_after;
      stopped = stopped || f >= stop_at;
      return !stopped;
    }), CGAL::NLPSS::Operation_cancelled) << stop_at;
    EXPECT_EQ(calls_after, 0u) << stop_at;
  }
}

TEST(HPSS, InterpolatesSamplesAndIsSmoothBetween)
{
  Noisy_case c("sphere", 5000);
  CGAL::HPSS_surface_3<K> hpss(c.samples, Length::spacings(4));
  double worst = 0;
  for (std::size_t i = 0; i < c.samples->size(); i += 7) {
    const auto pr = hpss.project(c.samples->point(i));
    worst = (std::max)(worst, (pr.point - c.samples->point(i)).norm());
    EXPECT_LT((pr.normal - c.samples->normal(i)).norm(), 1e-9);
  }
  std::printf("HPSS: max distance of a projected sample to itself %.3g (spacing %.3g)\n", worst,
              c.samples->average_spacing());
  EXPECT_LT(worst, 1e-9 * c.samples->average_spacing());
  // Between two neighbouring samples, f varies continuously: small steps give small changes.
  const Vector3 a = c.samples->point(0);
  std::vector<CGAL::NLPSS::Neighbor> nn;
  c.samples->k_nearest(a, 2, nn);
  const Vector3 b = c.samples->point(nn[1].first);
  double prev = hpss.evaluate(a).value, max_jump = 0;
  for (int k = 1; k <= 1000; ++k) {
    const double f = hpss.evaluate(a + (b - a) * (k / 1000.0)).value;
    max_jump = (std::max)(max_jump, std::abs(f - prev));
    prev = f;
  }
  std::printf("HPSS: max jump of f along a segment of 1000 steps: %.3g (segment %.3g)\n", max_jump, (b - a).norm());
  EXPECT_LT(max_jump, 0.01 * (b - a).norm());
}

template <class Model>
void check_invariances(const Noisy_case& c, const char* name)
{
  Model m(c.samples, Length::spacings(6));
  // rigid motion + uniform scale applied to the samples
  const double scale = 37.5;
  const Eigen::Matrix3d Rm = Eigen::AngleAxisd(0.7, Vector3(1, 2, 3).normalized()).toRotationMatrix();
  const Vector3 tr(1e3, -20, 5);
  std::vector<Vector3> P, N;
  for (std::size_t i = 0; i < c.samples->size(); ++i) {
    P.push_back(scale * (Rm * c.samples->point(i)) + tr);
    N.push_back(Rm * c.samples->normal(i));
  }
  auto moved = std::make_shared<const CGAL::PSS_sample_set_3>(P, N);
  EXPECT_NEAR(moved->average_spacing(), scale * c.samples->average_spacing(), 1e-9 * moved->average_spacing());
  Model mm(moved, Length::spacings(6));
  double worst = 0, idem = 0;
  for (std::size_t i = 0; i < c.samples->size(); i += 97) {
    const Vector3 x = c.samples->point(i);
    const auto a = m.project(x);
    const auto b = mm.project(scale * (Rm * x) + tr);
    worst = (std::max)(worst, (scale * (Rm * a.point) + tr - b.point).norm() / (scale * c.samples->average_spacing()));
    idem = (std::max)(idem, (m.project(a.point).point - a.point).norm() / c.samples->average_spacing());
  }
  std::printf("%s: invariance error %.3g s, idempotence error %.3g s\n", name, worst, idem);
  EXPECT_LT(worst, 1e-6);
  EXPECT_LT(idem, 1e-5);
}

TEST(AllModels, IdempotentAndInvariantUnderSimilarity)
{
  Noisy_case c("torus", 5000);
  check_invariances<CGAL::SPSS_surface_3<K>>(c, "SPSS");
  check_invariances<CGAL::IMLS_surface_3<K>>(c, "IMLS");
  check_invariances<CGAL::APSS_surface_3<K>>(c, "APSS");
  check_invariances<CGAL::RIMLS_surface_3<K>>(c, "RIMLS");
  check_invariances<CGAL::HPSS_surface_3<K>>(c, "HPSS");
}

TEST(AllModels, SequentialEqualsParallelAndRuns_Repeat)
{
  Noisy_case c("torus", 5000);
  CGAL::APSS_surface_3<K> apss(c.samples, Length::spacings(6));
  Point_list a = c.pts, b = c.pts, d = c.pts;
  CGAL::project_onto_point_set_surface<CGAL::Sequential_tag>(a, apss, np());
  CGAL::project_onto_point_set_surface<CGAL::Parallel_tag>(b, apss, np());
  CGAL::project_onto_point_set_surface<CGAL::Parallel_tag>(d, apss, np());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].first, b[i].first);
    ASSERT_EQ(a[i].second, b[i].second);
    ASSERT_EQ(b[i].first, d[i].first);
  }
}

TEST(AllModels, CallbackCancelsAndLeavesInputUnchanged)
{
  Noisy_case c("sphere", 3000);
  CGAL::APSS_surface_3<K> apss(c.samples, Length::spacings(4));
  Point_list p = c.pts;
  double last = -1;
  const bool done = CGAL::project_onto_point_set_surface<CGAL::Parallel_tag>(
      p, apss, np().callback([&](double f) { last = f; return f < 0.3; }));
  EXPECT_FALSE(done);
  EXPECT_GE(last, 0.3);
  for (std::size_t i = 0; i < p.size(); ++i) ASSERT_EQ(p[i].first, c.pts[i].first);
}

TEST(SampleSet, RejectsInvalidInputWithClearErrors)
{
  using CGAL::NLPSS::Invalid_point_set;
  using CGAL::NLPSS::Invalid_parameter;
  Point_list good = sphere_samples(1, 100);
  EXPECT_THROW(make_samples(Point_list()), Invalid_point_set);
  EXPECT_THROW(make_samples(Point_list(good.begin(), good.begin() + 7)), Invalid_point_set);
  EXPECT_NO_THROW(make_samples(Point_list(good.begin(), good.begin() + 8)));
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    Point_list p = good;
    p[5].first = Point(bad, 0, 0);
    EXPECT_THROW(make_samples(p), Invalid_point_set);
    p = good;
    p[5].second = Vector(0, bad, 0);
    EXPECT_THROW(make_samples(p), Invalid_point_set);
  }
  Point_list zero_normal = good;
  zero_normal[3].second = Vector(0, 0, 0);
  EXPECT_THROW(make_samples(zero_normal), Invalid_point_set);
  Point_list one_point(20, Point_with_normal(Point(1, 2, 3), Vector(0, 0, 1)));
  EXPECT_THROW(make_samples(one_point), Invalid_point_set);
  Point_list line;
  for (int i = 0; i < 50; ++i) line.emplace_back(Point(i, 2 * i, 3 * i), Vector(0, 0, 1));
  EXPECT_THROW(make_samples(line), Invalid_point_set);
  try {
    make_samples(zero_normal);
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("normal"), std::string::npos);
  }
  const auto s = make_samples(good);
  EXPECT_THROW(CGAL::APSS_surface_3<K>(s, Length::spacings(0)), Invalid_parameter);
  EXPECT_THROW(CGAL::APSS_surface_3<K>(s, Length::absolute(-1)), Invalid_parameter);
  EXPECT_THROW(CGAL::APSS_surface_3<K>(s, Length::spacings(std::numeric_limits<double>::quiet_NaN())),
               Invalid_parameter);
}

TEST(SampleSet, SpacingIsCGALsAverageSpacing)
{
  Noisy_case c("sphere", 3000);
  std::vector<Point> p;
  for (const auto& x : c.pts) p.push_back(x.first);
  EXPECT_DOUBLE_EQ(c.samples->average_spacing(), CGAL::compute_average_spacing<CGAL::Sequential_tag>(p, 6));
}

// The usable cell representatives: those of cell_representatives() where at least min_count
// remain and they are not degenerate; null (and the per-sample outputs cleared) for a zero,
// negative, NaN or infinite cell, too few cells, or cells all on one line.
TEST(SampleSet, UsableCellRepresentativesOrNull)
{
  using Set = CGAL::PSS_sample_set_3;
  const auto s = make_samples(sphere_samples(1, 2000));
  const double cell = 3 * s->average_spacing();
  std::vector<std::uint32_t> of;
  std::vector<Vector3> sums;
  const auto r = Set::cell_representatives_if_usable(*s, cell, 64, &of, &sums);
  ASSERT_TRUE(r);
  const auto ref = Set::cell_representatives(*s, cell);
  ASSERT_EQ(r->size(), ref->size());
  for (std::size_t i = 0; i < r->size(); ++i) EXPECT_EQ(r->point(i), ref->point(i));
  EXPECT_EQ(of.size(), s->size());
  EXPECT_EQ(sums.size(), r->size());
  for (const double bad : {0.0, -cell, std::nan(""), std::numeric_limits<double>::infinity()}) {
    EXPECT_FALSE(Set::cell_representatives_if_usable(*s, bad, 64, &of, &sums));
    EXPECT_TRUE(of.empty() && sums.empty());
  }
  EXPECT_FALSE(Set::cell_representatives_if_usable(*s, cell, r->size() + 1, &of, &sums));
  EXPECT_TRUE(of.empty() && sums.empty());
  // Two parallel lines of samples, cells wider than their gap: every representative on one line.
  Point_list lines;
  for (int i = 0; i < 200; ++i) lines.emplace_back(Point(0.01 * i, 0, 0), Vector(0, 0, 1));
  for (int i = 0; i < 200; ++i) lines.emplace_back(Point(0.01 * i, 0.001, 0), Vector(0, 0, 1));
  EXPECT_FALSE(Set::cell_representatives_if_usable(*make_samples(lines), 0.05, 1, &of, &sums));
  EXPECT_TRUE(of.empty() && sums.empty());
}

// Cell representatives of other normals than the samples' (the selection's independent ones):
// binned and averaged from those, one per sample or an Invalid_parameter.
TEST(SampleSet, CellRepresentativesOfGivenNormals)
{
  using Set = CGAL::PSS_sample_set_3;
  const auto s = make_samples(sphere_samples(1, 2000));
  const double cell = 3 * s->average_spacing();
  std::vector<Vector3> flipped(s->size());
  for (std::size_t i = 0; i < s->size(); ++i) flipped[i] = -s->normal(i);
  std::vector<std::uint32_t> of, of_flipped;
  std::vector<Vector3> sums, sums_flipped;
  const auto r = Set::cell_representatives(*s, cell, &of, &sums);
  const auto f = Set::cell_representatives(*s, cell, &of_flipped, &sums_flipped, &flipped);
  ASSERT_EQ(r->size(), f->size());
  EXPECT_EQ(of, of_flipped);
  for (std::size_t c = 0; c < r->size(); ++c) {
    EXPECT_EQ(r->point(c), f->point(c));
    EXPECT_LT((r->normal(c) + f->normal(c)).norm(), 1e-12);
    EXPECT_LT((sums[c] + sums_flipped[c]).norm(), 1e-12);
  }
  flipped.pop_back();
  EXPECT_THROW(Set::cell_representatives(*s, cell, nullptr, nullptr, &flipped), CGAL::NLPSS::Invalid_parameter);
}

// The selection's query samples: exactly min(count, N) of them, distinct and increasing.
TEST(SampleSet, QuerySamplesAreExactlyTheCount)
{
  using CGAL::NLPSS::internal::query_samples;
  EXPECT_EQ(query_samples(10, 3), (std::vector<std::size_t>{1, 5, 8}));
  EXPECT_EQ(query_samples(5, 20).size(), 5u);
  EXPECT_TRUE(query_samples(5, 0).empty());
  EXPECT_TRUE(query_samples(0, 4).empty());
  for (const std::size_t n : {13000u, 20000u, 413000u}) {
    const auto q = query_samples(n, 12000);
    EXPECT_EQ(q.size(), (std::min<std::size_t>)(n, 12000));
    for (std::size_t k = 1; k < q.size(); ++k) EXPECT_LT(q[k - 1], q[k]);
    EXPECT_LT(q.back(), n);
  }
}

TEST(AllModels, DegenerateButValidInput)
{
  // Duplicated samples and a sparse region: results stay finite and near the data, flagged.
  Point_list pts = sphere_samples(1, 2000);
  for (int i = 0; i < 500; ++i) pts.push_back(pts[i]);              // duplicates
  pts.emplace_back(Point(0, 0, 3), Vector(0, 0, 1));                  // an isolated sample
  const auto s = make_samples(pts);
  CGAL::APSS_surface_3<K> apss(s, Length::spacings(3));
  const auto far = apss.project(Vector3(0, 0, 2.5));
  EXPECT_TRUE(far.point.allFinite());
  EXPECT_TRUE(far.flags & CGAL::NLPSS::SUPPORT_GROWN);
  EXPECT_LT(std::sqrt(s->nearest(far.point).second), 1.0);  // stays near the data
  const auto on = apss.project(Vector3(0.6, 0.8, 0.01));
  EXPECT_NEAR(on.point.norm(), 1, 1e-6);
  EXPECT_FALSE(on.flags & CGAL::NLPSS::SUPPORT_GROWN);
  // A coplanar but collinear-in-places neighbourhood: a scan line.
  Point_list scan;
  for (int i = 0; i < 200; ++i) scan.emplace_back(Point(0.01 * i, 0, 0), Vector(0, 0, 1));
  for (int i = 0; i < 200; ++i) scan.emplace_back(Point(0.01 * i, 1, 0), Vector(0, 0, 1));
  const auto ss = make_samples(scan);
  for (double t : {2.0, 10.0}) {
    CGAL::APSS_surface_3<K> a(ss, Length::spacings(t));
    const auto r = a.project(Vector3(1, 0.01, 0.05));
    EXPECT_TRUE(r.point.allFinite());
    EXPECT_NEAR(r.point.z(), 0, 1e-9);
  }
}

// The automatic scale on the smallest and on degenerate inputs: a valid choice among the
// candidates (finite, positive, its score finite) and a finite projection at it, or a clear
// exception, never a crash or NaN; noise-free planar input gets no noise.
TEST(AllModels, LocalScaleSelectionOnTinyAndDegenerateInput)
{
  auto check = [](const char* what, const Point_list& pts) {
    SCOPED_TRACE(what);
    const Samples s = make_samples(pts);
    const CGAL::APSS_surface_3<K> apss(s, Length::spacings(2));
    CGAL::NLPSS::Scale_selection sel;
    try {
      sel = CGAL::NLPSS::select_local_scale<CGAL::Sequential_tag>(apss);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "threw: " << e.what();
      return sel;
    }
    EXPECT_TRUE(std::isfinite(sel.scale) && sel.scale > 0);
    EXPECT_TRUE(std::isfinite(sel.prediction_rms) && sel.prediction_rms >= 0);
    EXPECT_FALSE(sel.scores.empty());
    bool among = false;
    for (const auto& c : sel.scores) among = among || c.scale == sel.scale;
    EXPECT_TRUE(among);
    EXPECT_LE(sel.queries, pts.size());
    const auto r = apss.at_scale(Length::absolute(sel.scale)).project(v3(pts.front().first) + Vector3(0, 0, 0.01));
    EXPECT_TRUE(r.point.allFinite());
    return sel;
  };
  // The smallest accepted set: 8 samples of a plane.
  Point_list tiny;
  for (int i = 0; i < 8; ++i) tiny.emplace_back(Point(0.1 * (i % 4), 0.1 * (i / 4), 0), Vector(0, 0, 1));
  EXPECT_LT(check("8 samples of a plane", tiny).prediction_rms, 1e-9);
  // Two scan lines (every neighbourhood collinear at small scales).
  Point_list scan;
  for (int i = 0; i < 300; ++i) scan.emplace_back(Point(0.01 * i, 0, 0), Vector(0, 0, 1));
  for (int i = 0; i < 300; ++i) scan.emplace_back(Point(0.01 * i, 0.5, 0), Vector(0, 0, 1));
  EXPECT_LT(check("two scan lines", scan).prediction_rms, 1e-9);
  // Every sample 3 times over; 20 times over the spacing is zero and the sample set says so.
  Point_list dup, dup20;
  for (const auto& p : sphere_samples(1, 100)) {
    for (int k = 0; k < 3; ++k) dup.push_back(p);
    for (int k = 0; k < 20; ++k) dup20.push_back(p);
  }
  check("duplicates", dup);
  EXPECT_THROW(make_samples(dup20), CGAL::NLPSS::Invalid_point_set);
  // An isolated sample far from a small sphere.
  Point_list lone = sphere_samples(1, 60);
  lone.emplace_back(Point(0, 0, 50), Vector(0, 0, 1));
  check("an isolated sample", lone);
}

TEST(AllModels, WorksOnPointSet3)
{
  CGAL::Point_set_3<Point> ps;
  ps.add_normal_map();
  for (const auto& p : sphere_samples(2, 2000)) ps.insert(p.first, p.second);
  CGAL::APSS_surface_3<K> apss(ps, Length::spacings(4), ps.parameters());
  CGAL::project_onto_point_set_surface<CGAL::Parallel_tag>(ps, apss, ps.parameters());
  for (auto idx : ps) EXPECT_NEAR(std::sqrt((ps.point(idx) - CGAL::ORIGIN).squared_length()), 2, 1e-9);
}
