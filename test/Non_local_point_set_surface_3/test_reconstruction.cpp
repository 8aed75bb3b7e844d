// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Reconstruction (issue 4): the implicit function adaptor, both meshers, ground truth.
// Inputs are small (a few thousand samples, coarse criteria) so that each test takes seconds.
#include <CGAL/nlpss_surface_reconstruction_delaunay.h>
#include <CGAL/Point_set_surface_implicit_function_3.h>
#include <CGAL/APSS_surface_3.h>
#include <CGAL/Non_local_point_set_surface_3.h>

#include <CGAL/Point_set_3.h>
#include <CGAL/Polyhedron_3.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/repair.h>
#include <CGAL/boost/graph/helpers.h>

#include <gtest/gtest.h>
#include <nlpss_test_shapes.h>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/parallel_for.h>
#endif

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <limits>
#include <thread>

using namespace nlpss_test;
using CGAL::NLPSS::Length;
using CGAL::NLPSS::Vector3;
using Samples = std::shared_ptr<const CGAL::PSS_sample_set_3>;
using APSS = CGAL::APSS_surface_3<K>;
using NLPSS_surface = CGAL::Non_local_point_set_surface_3<K>;
using Function = CGAL::Point_set_surface_implicit_function_3<APSS>;
using SM = CGAL::Surface_mesh<Point>;
using Polyhedron = CGAL::Polyhedron_3<K>;
namespace NP = CGAL::NLPSS::parameters;
namespace PMP = CGAL::Polygon_mesh_processing;
using CGAL::NLPSS::Mesher;
using CGAL::NLPSS::Reconstruction_report;

namespace {

double now()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct Input
{
  Mesh mesh;
  double diag = 0;
  Point_list points;
  Samples samples;
};

// Noisy samples (sigma = 0.5% of the bbox diagonal) with jet normals.
Input make_input(const std::string& shape, std::size_t n, double sigma_rel = 0.005, std::uint64_t seed = 1)
{
  Input in;
  in.mesh = make_shape(shape);
  in.diag = bbox_diagonal(in.mesh);
  in.points = sample(in.mesh, n, sigma_rel * in.diag, seed);
  in.samples = std::make_shared<const CGAL::PSS_sample_set_3>(in.points, np());
  return in;
}

// Triangles of a face graph.
template <class FG>
std::vector<K::Triangle_3> triangles_of(const FG& g)
{
  std::vector<K::Triangle_3> t;
  for (auto f : faces(g)) {
    std::vector<Point> p;
    for (auto v : vertices_around_face(halfedge(f, g), g)) p.push_back(get(CGAL::vertex_point, g, v));
    t.emplace_back(p[0], p[1], p[2]);
  }
  return t;
}

// The triangles rotated to start at their smallest vertex (which keeps the orientation) and
// sorted: equal for two meshes with the same faces in any order (the output order of the
// meshers follows memory addresses).
template <class FG>
std::vector<std::array<Point, 3>> sorted_triangles(const FG& g)
{
  std::vector<std::array<Point, 3>> t;
  for (const auto& tr : triangles_of(g)) {
    std::array<Point, 3> a = {tr[0], tr[1], tr[2]};
    std::rotate(a.begin(), std::min_element(a.begin(), a.end()), a.end());
    t.push_back(a);
  }
  std::sort(t.begin(), t.end());
  return t;
}

struct Mesh_errors { double hausdorff = 0, rms = 0, to_truth_max = 0, from_truth_max = 0; };

// Two-sided distances between a mesh and the true surface, relative to the bbox diagonal.
// Mesh -> truth over the vertices and 3 points per face; truth -> mesh over the truth's vertices.
template <class FG>
Mesh_errors compare(const FG& g, const Input& in)
{
  const Ground_truth gt(in.mesh);
  std::vector<Point> pts;
  const auto tris = triangles_of(g);
  for (const auto& t : tris) {
    pts.push_back(t[0]);
    pts.push_back(CGAL::centroid(t));
    pts.push_back(CGAL::barycenter(t[0], 0.6, t[1], 0.2, t[2], 0.2));
    pts.push_back(CGAL::barycenter(t[0], 0.2, t[1], 0.6, t[2], 0.2));
  }
  Mesh_errors e;
  double s2 = 0;
  for (const auto& p : pts) {
    const double d = gt.distance(p);
    s2 += d * d;
    e.to_truth_max = (std::max)(e.to_truth_max, d);
  }
  e.rms = std::sqrt(s2 / pts.size()) / in.diag;
  using Prim = CGAL::AABB_triangle_primitive<K, std::vector<K::Triangle_3>::const_iterator>;
  CGAL::AABB_tree<CGAL::AABB_traits<K, Prim>> tree(tris.begin(), tris.end());
  tree.accelerate_distance_queries();
  for (std::size_t i = 0; i < in.mesh.vertices.size(); i += 3)
    e.from_truth_max = (std::max)(e.from_truth_max, std::sqrt(tree.squared_distance(in.mesh.vertices[i])));
  e.to_truth_max /= in.diag;
  e.from_truth_max /= in.diag;
  e.hausdorff = (std::max)(e.to_truth_max, e.from_truth_max);
  return e;
}

template <class FG>
int euler_characteristic(const FG& g)
{
  return int(num_vertices(g)) - int(num_edges(g)) + int(num_faces(g));
}

// Closed, valid, 2-manifold (no non-manifold vertex), outward, without self-intersection.
template <class FG>
void expect_closed_manifold(const FG& g, int euler)
{
  EXPECT_TRUE(CGAL::is_valid_polygon_mesh(g));
  EXPECT_TRUE(CGAL::is_triangle_mesh(g));
  EXPECT_TRUE(CGAL::is_closed(g));
  FG copy = g;
  EXPECT_EQ(PMP::duplicate_non_manifold_vertices(copy), 0u);
  EXPECT_TRUE(PMP::is_outward_oriented(g));
  EXPECT_FALSE(PMP::does_self_intersect(g));
  EXPECT_EQ(euler_characteristic(g), euler);
}

void print(const char* what, const Reconstruction_report& r, const Mesh_errors& e)
{
  std::printf("%-34s V=%5zu F=%5zu evals=%8zu build %.2fs mesh %.2fs normals %.2fs | Hausdorff %.3f%% RMS %.4f%% of diag\n",
              what, r.number_of_vertices, r.number_of_faces, r.evaluations, r.build_seconds, r.mesh_seconds,
              r.normal_seconds, 100 * e.hausdorff, 100 * e.rms);
}

} // namespace

// ---- the implicit function ----------------------------------------------------------------

TEST(ReconstructionFunction, SignsInnerPointBoundingSphereAndFarField)
{
  const Input in = make_input("sphere", 3000);
  const APSS apss(in.samples, Length::spacings(4));
  const Function f(apss);
  // Inner point: f < 0, inside the unit sphere.
  const Point inner = f.get_inner_point();
  EXPECT_LT(f(inner), 0);
  EXPECT_LT(std::sqrt(CGAL::squared_distance(inner, Point(0, 0, 0))), 1.0);
  // Bounding sphere encloses the data, with margin; f > 0 on it.
  const auto bs = f.bounding_sphere();
  const double R = std::sqrt(bs.squared_radius());
  for (const auto& p : in.points) EXPECT_LT(std::sqrt(CGAL::squared_distance(p.first, bs.center())), R);
  Rng rng(5);
  for (int i = 0; i < 200; ++i) {
    Vector3 d(rng.gaussian(), rng.gaussian(), rng.gaussian());
    d.normalize();
    // Along rays from the centre: negative inside, one sign change, positive outside.
    int changes = 0;
    double prev = f(Point(0, 0, 0));
    EXPECT_LT(prev, 0);
    for (int k = 1; k <= 200; ++k) {
      const double r = 5.0 * k / 200;
      const double v = f(Point(r * d.x(), r * d.y(), r * d.z()));
      ASSERT_TRUE(std::isfinite(v));
      if ((v < 0) != (prev < 0)) ++changes;
      prev = v;
    }
    EXPECT_EQ(changes, 1) << "ray " << i;
    EXPECT_GT(prev, 0);
  }
  // Far from the data: the far field, ~ the signed distance.
  EXPECT_EQ(f.region(Point(10, 0, 0)), Function::FAR_FIELD);
  EXPECT_NEAR(CGAL::to_double(f(Point(10, 0, 0))), 9.0, 0.3);
  EXPECT_EQ(f.region(Point(1, 0, 0)), Function::NEAR_DATA);
  // Continuity across the blend band: no jump larger than what the slope allows.
  double last = f(Point(1, 0, 0));
  const double t0 = f.t0();
  for (int k = 1; k <= 400; ++k) {
    const double r = 1 + 5 * t0 * k / 400.0;
    const double v = f(Point(r, 0, 0));
    EXPECT_LT(std::abs(v - last), 3 * (5 * t0 / 400.0)) << "r = " << r;
    last = v;
  }
  // Gradient: unit outward normal on the surface.
  const K::Vector_3 n = f.normal(Point(0, 0, 1));
  EXPECT_GT(n.z(), 0.98);
}

TEST(ReconstructionFunction, CopiesShareStateAndCountEvaluations)
{
  const Input in = make_input("sphere", 2000);
  const Function f(APSS(in.samples, Length::spacings(4)));
  const Function g = f;  // cheap: shares the state
  f.reset_number_of_evaluations();
  g(Point(0, 0, 0.5));
  f(Point(0, 0, 0.5));
  EXPECT_EQ(f.number_of_evaluations(), 2u);
  EXPECT_EQ(&f.surface(), &g.surface());
  std::function<K::FT(Point)> stored = f;  // what Implicit_surface_3 does
  EXPECT_EQ(stored(Point(0, 0, 0.5)), f(Point(0, 0, 0.5)));
}

TEST(ReconstructionFunction, ConcurrentCallsMatchSequentialApssAndNlpss)
{
  const Input in = make_input("torus", 2500);
  const Function fa(APSS(in.samples, Length::spacings(4)));
  CGAL::NLPSS::Parameters prm;
  const NLPSS_surface nl(in.samples, prm);
  const CGAL::Point_set_surface_implicit_function_3<NLPSS_surface> fn(nl);
  Rng rng(11);
  std::vector<Point> q;
  for (int i = 0; i < 4000; ++i)
    q.emplace_back(3 * rng.uniform() - 1.5, 3 * rng.uniform() - 1.5, 1.2 * rng.uniform() - 0.6);
  std::vector<double> sa(q.size()), sn(q.size()), pa(q.size()), pn(q.size());
  for (std::size_t i = 0; i < q.size(); ++i) { sa[i] = fa(q[i]); sn[i] = fn(q[i]); }
#ifdef CGAL_LINKED_WITH_TBB
  for (int round = 0; round < 3; ++round) {
    tbb::parallel_for(std::size_t(0), q.size(), [&](std::size_t i) {
      const Function fa_copy = fa;  // copies on every thread too
      pa[i] = fa_copy(q[i]);
      pn[i] = fn(q[i]);
    });
    for (std::size_t i = 0; i < q.size(); ++i) {
      ASSERT_EQ(sa[i], pa[i]) << i;
      ASSERT_EQ(sn[i], pn[i]) << i;
    }
  }
#else
  GTEST_SKIP() << "TBB not available";
#endif
}

// ---- meshing ------------------------------------------------------------------------------

TEST(Reconstruction, SphereSurfaceMesherApssSurfaceMesh)
{
  const Input in = make_input("sphere", 3000);
  const APSS apss(in.samples, Length::spacings(6));
  SM mesh;
  Reconstruction_report rep;
  ASSERT_TRUE(CGAL::point_set_surface_reconstruction_delaunay(apss, mesh, NP::report(&rep).random_seed(1)));
  const Mesh_errors e = compare(mesh, in);
  print("sphere APSS Surface_mesher SM", rep, e);
  expect_closed_manifold(mesh, 2);
  EXPECT_TRUE(rep.closed);
  EXPECT_EQ(rep.removed_faces, 0u);
  EXPECT_EQ(rep.border_faces, 0u);
  EXPECT_LE(e.hausdorff, 0.01);
  EXPECT_LE(e.rms, 0.003);
  // Vertex normals: a "v:normal" map, unit, close to the true normals.
  auto nm = mesh.property_map<SM::Vertex_index, K::Vector_3>("v:normal");
  ASSERT_TRUE(nm.second);
  double worst = 1;
  for (auto v : vertices(mesh)) {
    const K::Vector_3 n = nm.first[v];
    const K::Vector_3 r = mesh.point(v) - CGAL::ORIGIN;
    worst = (std::min)(worst, n * r / std::sqrt(r.squared_length()));
  }
  EXPECT_GT(worst, 0.95);
}

TEST(Reconstruction, TorusMesh3ApssPolyhedron)
{
  const Input in = make_input("torus", 3000);
  const APSS apss(in.samples, Length::spacings(6));
  Polyhedron mesh;
  Reconstruction_report rep;
  ASSERT_TRUE(CGAL::point_set_surface_reconstruction_delaunay(apss, mesh, NP::mesher(Mesher::mesh_3).report(&rep)));
  const Mesh_errors e = compare(mesh, in);
  print("torus APSS Mesh_3 Polyhedron", rep, e);
  expect_closed_manifold(mesh, 0);
  EXPECT_LE(e.hausdorff, 0.01);
  EXPECT_LE(e.rms, 0.003);
}

TEST(Reconstruction, TorusSurfaceMesherApssPolyhedronWithNormalMap)
{
  const Input in = make_input("torus", 3000);
  const APSS apss(in.samples, Length::spacings(6));
  Polyhedron mesh;
  std::map<Polyhedron::Vertex_const_handle, K::Vector_3> normals;
  Reconstruction_report rep;
  ASSERT_TRUE(CGAL::point_set_surface_reconstruction_delaunay(
      apss, mesh, NP::report(&rep).vertex_normal_map(boost::make_assoc_property_map(normals))));
  const Mesh_errors e = compare(mesh, in);
  print("torus APSS Surface_mesher Polyh.", rep, e);
  expect_closed_manifold(mesh, 0);
  EXPECT_EQ(normals.size(), num_vertices(mesh));
  EXPECT_LE(e.hausdorff, 0.01);
  EXPECT_LE(e.rms, 0.003);
}

TEST(Reconstruction, SphereNlpssOneCallBothMeshers)
{
  const Input in = make_input("sphere", 2000);
  for (Mesher m : {Mesher::surface_mesher, Mesher::mesh_3}) {
    SM mesh;
    Reconstruction_report rep;
    std::vector<double> progress;
    const std::function<bool(double)> cb = [&](double x) { progress.push_back(x); return true; };
    ASSERT_TRUE(CGAL::nlpss_surface_reconstruction_delaunay(
        in.points, mesh,
        NP::mesher(m).error_bound(0.04).report(&rep).point_map(point_map()).normal_map(normal_map()).callback(cb)));
    const Mesh_errors e = compare(mesh, in);
    print(m == Mesher::mesh_3 ? "sphere NLPSS Mesh_3 SM" : "sphere NLPSS Surface_mesher SM", rep, e);
    expect_closed_manifold(mesh, 2);
    EXPECT_LE(e.hausdorff, 0.01);
    EXPECT_LE(e.rms, 0.003);
    ASSERT_FALSE(progress.empty());
    EXPECT_TRUE(std::is_sorted(progress.begin(), progress.end()));
    EXPECT_EQ(progress.back(), 1.0);
    EXPECT_GT(progress.size(), 5u);
  }
}

TEST(Reconstruction, ReliefNlpssAgainstApssBestScale)
{
  // A self-similar relief: 120 identical dimples on a sphere.
  // Small (every oracle call is a full O(N) NLPSS evaluation): the benchmark has large runs.
  const Input in = make_input("dimpled_sphere", 3000, 0.003, 2);
  const auto crit = NP::facet_radius(3.0).facet_distance(0.2).error_bound(0.04).mesher(Mesher::mesh_3);
  double best_apss = 1e9, best_t = 0;
  for (double t : {3.0, 4.0, 6.0}) {
    SM mesh;
    Reconstruction_report rep;
    ASSERT_TRUE(CGAL::point_set_surface_reconstruction_delaunay(APSS(in.samples, Length::spacings(t)), mesh,
                                                                crit.report(&rep)));
    const Mesh_errors e = compare(mesh, in);
    char what[64];
    std::snprintf(what, sizeof what, "dimpled APSS t=%g s Mesh_3", t);
    print(what, rep, e);
    if (e.rms < best_apss) { best_apss = e.rms; best_t = t; }
  }
  SM mesh;
  Reconstruction_report rep;
  const NLPSS_surface nl(in.samples, CGAL::NLPSS::Parameters());
  ASSERT_TRUE(CGAL::point_set_surface_reconstruction_delaunay(nl, mesh, crit.report(&rep)));
  const Mesh_errors e = compare(mesh, in);
  print("dimpled NLPSS Mesh_3", rep, e);
  std::printf("dimpled sphere: mesh RMS NLPSS %.4f%% vs APSS best (t = %g s) %.4f%% of diag (ratio %.3f)\n",
              100 * e.rms, best_t, 100 * best_apss, e.rms / best_apss);
  expect_closed_manifold(mesh, 2);
  EXPECT_LE(e.hausdorff, 0.01);
  EXPECT_LE(e.rms, 0.003);
  // The filtering tests (test_nlpss.cpp, NLPSS_accuracy) guard NLPSS <= 1.3 x the best APSS:
  // the mesh must not lose more than that.
  EXPECT_LE(e.rms, 1.3 * best_apss);

  // The interpolated evaluation (fast meshing): same guard against APSS; measured 1.04-1.2 x
  // the exact evaluation's mesh RMS (user manual, "Fast Evaluation for Meshing"), guarded at 1.3 x.
  CGAL::NLPSS::Parameters fast;
  fast.evaluation = CGAL::NLPSS::Evaluation::interpolated;
  SM mesh_fast;
  Reconstruction_report rep_fast;
  ASSERT_TRUE(CGAL::point_set_surface_reconstruction_delaunay(NLPSS_surface(in.samples, fast), mesh_fast,
                                                              crit.report(&rep_fast)));
  const Mesh_errors ef = compare(mesh_fast, in);
  print("dimpled NLPSS interpolated Mesh_3", rep_fast, ef);
  std::printf("dimpled sphere: interpolated / exact evaluation: mesh RMS ratio %.3f, time ratio %.3f\n",
              ef.rms / e.rms, rep_fast.mesh_seconds / rep.mesh_seconds);
  expect_closed_manifold(mesh_fast, 2);
  // The progress bar's vertex estimate (the curvature of f at 64 samples) against the mesh:
  // 0.55-1.4 x on 20k-100k samples of seven shapes (doc/benchmarks.md, twenty-third run).
  for (const Reconstruction_report* r : {&rep, &rep_fast}) {
    const double q = r->expected_vertices / double(r->number_of_vertices);
    std::printf("dimpled sphere: expected / placed vertices %.0f / %zu = %.2f\n", r->expected_vertices,
                r->number_of_vertices, q);
    EXPECT_GT(q, 0.4);
    EXPECT_LT(q, 2.5);
  }
  // Parallel Mesh_3 places its vertices differently from run to run, and the maximum follows:
  // over 26 runs here 0.84-1.00 % of the diagonal (the exact evaluation's 0.82-0.90 %), ratio
  // 1.00-1.18 x; an absolute bound at 1 % failed on CI at 1.0009 % (0.824 % exact: 1.21 x).
  EXPECT_LE(ef.hausdorff, 1.3 * e.hausdorff);
  EXPECT_LE(ef.rms, 1.3 * best_apss);
  EXPECT_LE(ef.rms, 1.3 * e.rms);
}

TEST(ReconstructionFunction, InterpolatedEvaluationMatchesExactAtSamples)
{
  const Input in = make_input("dimpled_sphere", 2500, 0.003, 3);
  CGAL::NLPSS::Parameters fast;
  fast.evaluation = CGAL::NLPSS::Evaluation::interpolated;
  const NLPSS_surface exact(in.samples, CGAL::NLPSS::Parameters()), interp(in.samples, fast);
  // The samples' m_NL are those of the exact surface, bit for bit (precomputed once).
  for (std::size_t i = 0; i < in.samples->size(); i += 97)
    EXPECT_EQ(interp.non_local_displacement(i), exact.non_local_displacement(i));
  // Off the samples, f differs by the interpolation of m_NL over 8 neighbours: a fraction
  // of the noise (RMS; measured 0.07 sigma, 0.23 with the coarse spheres offset through the
  // results before the Hermite blend), and f keeps its sign far from the zero set.
  const double sigma = 0.003 * in.diag;
  double s2 = 0;
  int count = 0;
  for (std::size_t i = 0; i < in.samples->size(); i += 13) {
    for (double u : {-1.0, -0.3, 0.4, 1.0}) {
      const CGAL::NLPSS::Vector3 x = in.samples->point(i) + u * 3 * sigma * in.samples->normal(i);
      const double fe = exact.evaluate(x).value, fi = interp.evaluate(x).value;
      s2 += (fe - fi) * (fe - fi);
      ++count;
      if (std::abs(fe) > 2 * sigma) EXPECT_EQ(fe > 0, fi > 0);
    }
  }
  const double rms = std::sqrt(s2 / count);
  std::printf("interpolated vs exact f_NL off the samples: RMS difference %.3g sigma\n", rms / sigma);
  EXPECT_LE(rms, 0.2 * sigma);
}

// Exact samples of a sphere: every result is its sample, the coarse primitives cached at the
// samples are the sphere itself, and each term of the blend is the sphere turned by the error of
// its result normal (a quadratic height field over the results: the sphere's quartic term and
// the asymmetric neighbourhoods leave it about 1e-6 off). So the blend is the signed distance to
// the sphere up to that error times the reach of a term (its 8 nearest samples and the 6 s
// band of x), and its coarse part f^t0 to rounding.
// (S_t0 over the samples: the means of cell representatives lie inside a curved surface.)
TEST(ReconstructionFunction, InterpolatedEvaluationReproducesSphere)
{
  const Vector3 c(0.3, -2.0, 1.5);
  const double R = 2.0;
  Point_list pts;
  for (const auto& d : fibonacci_directions(3000)) pts.emplace_back(Point(c.x(), c.y(), c.z()) + R * d, d);
  const auto samples = std::make_shared<const CGAL::PSS_sample_set_3>(pts, np());
  CGAL::NLPSS::Parameters prm;
  prm.evaluation = CGAL::NLPSS::Evaluation::interpolated;
  prm.coarse_cell = Length::spacings(0);
  const NLPSS_surface nl(samples, prm);
  const double s = samples->average_spacing();
  double normal_error = 0;  // of the results' normals
  for (std::size_t i = 0; i < samples->size(); ++i) {
    const CGAL::NLPSS::PSS_projection r = nl.project_sample(i);
    EXPECT_LT(std::abs((r.point - c).norm() - R), 1e-9 * R);
    normal_error = (std::max)(normal_error, (r.normal - (r.point - c).normalized()).norm());
  }
  EXPECT_LT(normal_error, 1e-4);  // measured 9.7e-6
  Rng rng(11);
  double worst = 0, worst_normal = 0, worst_coarse = 0;
  for (int i = 0; i < 500; ++i) {
    Vector3 d(rng.gaussian(), rng.gaussian(), rng.gaussian());
    d.normalize();
    const Vector3 x = c + (R + 6 * s * (rng.uniform() - 0.5)) * d;
    const CGAL::NLPSS::NLPSS_evaluation e = nl.evaluate_non_local(x);
    const double truth = (x - c).norm() - R;
    worst = (std::max)(worst, std::abs(e.value - truth));
    worst_coarse = (std::max)(worst_coarse, std::abs(e.coarse_value - truth));
    worst_normal = (std::max)(worst_normal, (e.normal - (x - c).normalized()).norm());
    EXPECT_LT((e.base_normal - (x - c).normalized()).norm(), 1e-9);
  }
  std::printf("interpolated f_NL on an exact sphere: max |f - signed distance| = %.3g R, normals %.3g "
              "(results' normals %.3g), f^t0 %.3g R\n", worst / R, worst_normal, normal_error, worst_coarse / R);
  EXPECT_LT(worst_coarse, 1e-9 * R);
  EXPECT_LT(worst, 10 * s * normal_error + 1e-9 * R);
  EXPECT_LT(worst_normal, 2 * normal_error + 1e-9);
}

TEST(Reconstruction, OpenHemisphereIsTrimmed)
{
  Input in;
  in.mesh = make_shape("sphere");
  in.diag = bbox_diagonal(in.mesh);
  for (const auto& p : sample(in.mesh, 4000, 0.003 * in.diag, 3))
    if (p.first.z() > 0) in.points.push_back(p);
  in.samples = std::make_shared<const CGAL::PSS_sample_set_3>(in.points, np());
  const APSS apss(in.samples, Length::spacings(5));
  for (Mesher m : {Mesher::surface_mesher, Mesher::mesh_3}) {
    SM mesh;
    Reconstruction_report rep;
    ASSERT_TRUE(CGAL::point_set_surface_reconstruction_delaunay(apss, mesh, NP::report(&rep).mesher(m)));
    std::printf("hemisphere %s: V=%zu F=%zu removed %zu faces (trim distance %.3f = %.1f s), %s\n",
                m == Mesher::mesh_3 ? "Mesh_3" : "Surface_mesher", rep.number_of_vertices, rep.number_of_faces,
                rep.removed_faces, rep.trim_distance, rep.trim_distance / rep.spacing, rep.message.c_str());
    EXPECT_GT(rep.removed_faces, 0u);
    EXPECT_FALSE(rep.closed);
    EXPECT_FALSE(CGAL::is_closed(mesh));
    EXPECT_FALSE(rep.message.empty());
    // No face off the data: every face centroid within the trim distance of a sample, and
    // nothing below the equator by more than the trim distance.
    const Function f(apss);
    const Ground_truth gt(in.mesh);
    double lowest = 1, worst_gt = 0;
    for (const auto& t : triangles_of(mesh)) {
      const Point c = CGAL::centroid(t);
      EXPECT_LE(f.distance_to_data(c), rep.trim_distance * (1 + 1e-9));
      lowest = (std::min)(lowest, c.z());
      worst_gt = (std::max)(worst_gt, gt.distance(c));
    }
    std::printf("  lowest centroid z = %.3f, max distance to the true sphere %.3f%% of diag\n", lowest,
                100 * worst_gt / in.diag);
    EXPECT_GT(lowest, -rep.trim_distance);
    EXPECT_LT(worst_gt, 0.01 * in.diag);
    // Border present, at the border of the data (the equator; the samples are selected by
    // their noisy z > 0): the surface is cut there, not continued.
    std::size_t border = 0;
    double zmin = 1, zmax = -1;
    for (auto h : halfedges(mesh)) {
      if (!CGAL::is_border(h, mesh)) continue;
      ++border;
      zmin = (std::min)(zmin, mesh.point(target(h, mesh)).z());
      zmax = (std::max)(zmax, mesh.point(target(h, mesh)).z());
    }
    std::printf("  border: %zu edges, z in [%.2f, %.2f] s, %zu faces cut or removed there\n", border,
                zmin / rep.spacing, zmax / rep.spacing, rep.border_faces);
    EXPECT_GT(border, 10u);
    EXPECT_GT(rep.border_faces, 0u);
    // Measured: z in [-0.63, 1.40] s (Surface_mesher), [-0.55, 1.28] s (Mesh_3); the faces
    // of the continuation reached -2 s before the cut (all faces within 2.5 s of a sample).
    EXPECT_GT(zmin, -1.5 * rep.spacing);
    EXPECT_LT(zmax, 3 * rep.spacing);
    EXPECT_GT(lowest, -rep.spacing);
  }
}

// Mesh_3's domain finds where a Voronoi edge crosses f = 0 from the values of f (see
// Implicit_surface_mesh_domain_3.h): the point must be as close to the zero as CGAL's
// bisection on the sign guarantees (half the error bound along the segment), in far fewer
// evaluations on a smooth f, and in no more than bisection's on a step.
TEST(Mesh3Domain, IntersectionsWithinTheErrorBoundFromFewValues)
{
  using Domain = CGAL::NLPSS::internal::Mesh_3_types<CGAL::Epick, CGAL::Sequential_tag>::Domain;
  using EK = CGAL::Epick;
  using P3 = EK::Point_3;
  const auto radius = [](const P3& p) { return std::sqrt((p - CGAL::ORIGIN).squared_length()); };
  const double relative_error = 1e-4;
  const CGAL::Bbox_3 box(-1, -1, -1, 1, 1, 1);
  const double tol = relative_error * std::sqrt(3.0);  // relative to half the box diagonal
  std::size_t calls = 0;
  const auto check = [&](const std::function<double(const P3&)>& f, const char* name,
                         const std::function<double(const P3&, const P3&)>& zero_along, double max_calls,
                         double segment_length) {
    std::function<double(const P3&)> counted = [&](const P3& p) { ++calls; return f(p); };
    const Domain d = CGAL::NLPSS::internal::make_implicit_mesh_domain<Domain>(counted, box, relative_error,
                                                                               std::vector<EK::Segment_3>());
    CGAL::Random rng(7);
    std::size_t crossing = 0, calls_in_intersections = 0;
    double worst = 0;
    for (int k = 0; k < 2000; ++k) {
      // Long segments across the box, or short ones near the sphere (as Mesh_3's Voronoi edges).
      const auto random_point = [&] { return P3(rng.get_double(-1, 1), rng.get_double(-1, 1), rng.get_double(-1, 1)); };
      P3 a = random_point(), b = random_point();
      if (segment_length < 1) {
        const EK::Vector_3 u = (a - CGAL::ORIGIN) / radius(a);
        a = CGAL::ORIGIN + (0.5 + rng.get_double(-segment_length, segment_length)) * u;
        b = a + segment_length * (b - CGAL::ORIGIN);
      }
      const EK::Segment_3 seg(a, b);
      const bool crosses = (f(a) < 0) != (f(b) < 0);
      calls = 0;
      const auto patch = d.do_intersect_surface_object()(seg);
      EXPECT_EQ(bool(patch), crosses) << name;
      EXPECT_EQ(calls, 2u) << name;
      const auto x = d.construct_intersection_object()(seg);
      if (!crosses) {
        EXPECT_EQ(std::get<2>(x), 0) << name << ": an intersection on a segment that does not cross";
        continue;
      }
      ++crossing;
      calls_in_intersections += calls - 2;  // the ends come from the cache
      ASSERT_EQ(std::get<2>(x), 2) << name;
      const double t = std::sqrt(CGAL::squared_distance(a, std::get<0>(x)));
      worst = (std::max)(worst, std::abs(t - zero_along(a, b)));
      // The same point from the other end (Surface_mesher does not orient the segments).
      const auto y = d.construct_intersection_object()(EK::Segment_3(b, a));
      EXPECT_EQ(std::get<0>(x), std::get<0>(y)) << name;
    }
    const double mean_calls = double(calls_in_intersections) / double(crossing);
    std::printf("%s: %zu crossings, %.2f evaluations each, worst error %.3g (bound %.3g)\n", name, crossing,
                mean_calls, worst, 0.5 * tol);
    EXPECT_GT(crossing, 200u) << name;
    EXPECT_LE(worst, 0.5 * tol * (1 + 1e-9)) << name;
    EXPECT_LE(mean_calls, max_calls) << name;
  };
  // The sphere of radius 0.5: the first zero from a (a unique one if a or b is inside).
  const auto sphere_zero = [](const P3& a, const P3& b) {
    const EK::Vector_3 u = (b - a) / std::sqrt(CGAL::squared_distance(a, b));
    const EK::Vector_3 pa = a - CGAL::ORIGIN;
    const double B = pa * u, C = pa * pa - 0.25;
    const double r = std::sqrt(B * B - C);
    return C < 0 ? -B + r : -B - r;  // from inside: the exit; from outside: the entry
  };
  // Bisection to this tolerance takes log2(|b - a| / tol): about 13 evaluations on the long
  // segments, 8 on the short ones.
  const auto sphere_f = [&](const P3& p) { return radius(p) - 0.5; };
  check(sphere_f, "sphere, segments across the box", sphere_zero, 7, 2);
  check(sphere_f, "sphere, segments of 0.05 near it", sphere_zero, 3.5, 0.05);
  check([](const P3& p) { return p.x() < 0.2 ? -1.0 : 1.0; }, "step at x = 0.2",
        [](const P3& a, const P3& b) {
          return (0.2 - a.x()) / (b.x() - a.x()) * std::sqrt(CGAL::squared_distance(a, b));
        },
        3 * 14, 2);
  // A ray from inside the sphere: clipped to the box, then the same search.
  std::function<double(const P3&)> sphere = [&](const P3& p) { return radius(p) - 0.5; };
  const Domain d = CGAL::NLPSS::internal::make_implicit_mesh_domain<Domain>(sphere, box, relative_error, std::vector<EK::Segment_3>());
  const EK::Ray_3 ray(P3(0.1, 0, 0), EK::Vector_3(1, 2, 3));
  ASSERT_TRUE(d.do_intersect_surface_object()(ray));
  const auto x = d.construct_intersection_object()(ray);
  EXPECT_NEAR(radius(std::get<0>(x)), 0.5, tol);
  // Where f is NaN (a model that cannot fit there) it counts as outside, as in CGAL's
  // labelling; the secant through a NaN value falls back to bisection, and the zero found is
  // still the sphere's, in fewer evaluations than bisection's 13 (measured: 6.3).
  check([&](const P3& p) { return radius(p) > 0.8 ? std::numeric_limits<double>::quiet_NaN() : radius(p) - 0.5; },
        "sphere, NaN beyond 0.8", sphere_zero, 10, 2);
}

// A zero of f at an end of a segment: 0 is outside (not < 0), so a segment from a zero to the
// inside crosses, and the intersection is that end, from either direction.
TEST(Mesh3Domain, ZeroAtAnEndIsTheIntersection)
{
  using Domain = CGAL::NLPSS::internal::Mesh_3_types<CGAL::Epick, CGAL::Sequential_tag>::Domain;
  using P3 = CGAL::Epick::Point_3;
  const double relative_error = 1e-4, tol = relative_error * std::sqrt(3.0);
  std::function<double(const P3&)> plane = [](const P3& p) { return p.x() - 0.25; };
  const Domain d = CGAL::NLPSS::internal::make_implicit_mesh_domain<Domain>(plane, CGAL::Bbox_3(-1, -1, -1, 1, 1, 1),
                                                                             relative_error, std::vector<CGAL::Epick::Segment_3>());
  CGAL::Random rng(3);
  for (int k = 0; k < 100; ++k) {
    const P3 a(0.25, rng.get_double(-1, 1), rng.get_double(-1, 1));
    const P3 b(rng.get_double(-1, 0.2), rng.get_double(-1, 1), rng.get_double(-1, 1));
    for (const auto& seg : {CGAL::Epick::Segment_3(a, b), CGAL::Epick::Segment_3(b, a)}) {
      ASSERT_TRUE(d.do_intersect_surface_object()(seg));
      const auto x = d.construct_intersection_object()(seg);
      ASSERT_EQ(std::get<2>(x), 2);
      EXPECT_LE(std::sqrt(CGAL::squared_distance(std::get<0>(x), a)), 0.5 * tol);
    }
    // Both ends on the zero set: neither is inside, no crossing.
    EXPECT_FALSE(d.do_intersect_surface_object()(CGAL::Epick::Segment_3(a, P3(0.25, 0, 0))));
  }
}

// A real shape with thin parts (CGAL's elephant), 20 000 samples at sigma 0.5 %: the two sides
// of a thin part interpenetrate and f changes sign inside it, a small closed component near
// the bounding box centre. Mesh_3's initial points (segments from the centre) all ended on
// it: only that component was meshed, then trimmed ("every facet was farther than the trim
// distance"). Seeded across the data, the elephant is meshed, every part of it.
TEST(Reconstruction, Mesh3SeededOnTheDataMeshesAShapeWithThinParts)
{
  Input in;
  if (!load_mesh(std::string(NLPSS_SHARED_DATA) + "/cgal/meshes/elephant.off", in.mesh)) GTEST_SKIP() << "no elephant.off";
  in.diag = bbox_diagonal(in.mesh);
  in.points = sample(in.mesh, 20000, 0.005 * in.diag, 1);
  SM mesh;
  Reconstruction_report rep;
  ASSERT_TRUE(CGAL::nlpss_surface_reconstruction_mesh_3(in.points, mesh,
                                                        NP::report(&rep).point_map(point_map()).normal_map(normal_map())))
      << rep.message;
  const Mesh_errors e = compare(mesh, in);
  print("elephant NLPSS Mesh_3", rep, e);
  EXPECT_GE(rep.number_of_vertices, 5000u);
  EXPECT_LE(e.from_truth_max, 0.03);  // no part of the elephant is missing
  EXPECT_LE(e.rms, 0.01);
}

// Mesh_3 stopped on 50 000 noisy samples of the fandisk with "is already inserted on surface"
// (after writing dump-bug.* to the working directory and crashing there), refining into one
// point of a sheet 0.57-1.0 away from the data where the old far field (tangent planes of the
// nearest cells) changed sign outside the shape. With the winding-number far field there is no
// such sheet: the fandisk must mesh, closed, near the truth, and no file may be written.
TEST(Reconstruction, Mesh3MeshesTheFandiskWithoutFarSheets)
{
  Input in;
  if (!load_mesh(std::string(NLPSS_SHARED_DATA) + "/cgal/meshes/fandisk.off", in.mesh)) GTEST_SKIP() << "no fandisk.off";
  in.diag = bbox_diagonal(in.mesh);
  in.points = sample(in.mesh, 50000, 0.005 * in.diag, 1);
  in.samples = std::make_shared<const CGAL::PSS_sample_set_3>(in.points, np());
  const NLPSS_surface nl(in.samples, CGAL::NLPSS::Parameters::for_meshing());
  const auto f = CGAL::make_point_set_surface_implicit_function_3(nl);
  std::remove("dump-bug.mesh");
  std::remove("dump-bug.binary.cgal");
  SM mesh;
  Reconstruction_report rep;
  // A budget far above the measured time (about 20 s) so that a refinement that runs away is
  // reported as a failure instead of outlasting the test's timeout.
  const auto start = std::chrono::steady_clock::now();
  const auto budget = [start](double) { return std::chrono::steady_clock::now() - start < std::chrono::seconds(300); };
  const bool ok = CGAL::point_set_surface_reconstruction_delaunay(
      f, mesh, NP::facet_radius(4).facet_distance(0.15).error_bound(0.03).mesher(Mesher::mesh_3).report(&rep).callback(budget));
  EXPECT_FALSE(std::ifstream("dump-bug.mesh").good());
  EXPECT_FALSE(std::ifstream("dump-bug.binary.cgal").good());
  ASSERT_TRUE(ok) << rep.message;
  expect_closed_manifold(mesh, 2);
  const Mesh_errors e = compare(mesh, in);
  print("fandisk NLPSS Mesh_3", rep, e);
  EXPECT_LE(e.rms, 0.002);            // the filtered samples: 0.00124
  EXPECT_LE(e.from_truth_max, 0.02);  // no part of the fandisk is missing
}

// Parallel Mesh_3 throws its refinement errors while the failing thread holds the locks of
// its conflict zone; left locked, a thread of higher priority needing one of those cells spins
// for ever (the fandisk test above, with the old far field, hung one CI run in a few). The error's dump hook, the one
// code that runs in the failing thread before the throw, must release them.
#ifdef CGAL_LINKED_WITH_TBB
TEST(Reconstruction, Mesh3ErrorHookReleasesTheFailingThreadsLocks)
{
  using C3T3 = CGAL::NLPSS::internal::Mesh_3_types<CGAL::Epick, CGAL::Parallel_if_available_tag>::C3T3;
  using Lock_grid = C3T3::Triangulation::Lock_data_structure;
  Lock_grid locks(CGAL::Bbox_3(0, 0, 0, 1, 1, 1), 8);
  C3T3 c3t3;
  c3t3.triangulation().set_lock_data_structure(&locks);
  const CGAL::Epick::Point_3 p(0.3, 0.6, 0.2), q(0.9, 0.1, 0.8);
  bool locked_then = false;
  std::thread failing([&] {
    ASSERT_TRUE(locks.try_lock(p));
    ASSERT_TRUE(locks.try_lock(q));
    locked_then = locks.is_locked(p) && locks.is_locked(q);
    CGAL::dump_c3t3(c3t3, "dump-bug");  // what Mesh_3 calls just before throwing its error
  });
  failing.join();
  EXPECT_TRUE(locked_then);
  EXPECT_FALSE(locks.is_locked(p));
  EXPECT_FALSE(locks.is_locked(q));
  EXPECT_FALSE(std::ifstream("dump-bug.mesh").good());
  c3t3.triangulation().set_lock_data_structure(nullptr);
}
#endif

TEST(Reconstruction, Mesh3ParallelRepeatedlyValid)
{
  const Input in = make_input("sphere", 2500);
  const Function f(APSS(in.samples, Length::spacings(6)));  // one function object for all runs
  std::size_t v0 = 0;
  for (int run = 0; run < 3; ++run) {
    SM mesh;
    Reconstruction_report rep;
    ASSERT_TRUE(CGAL::point_set_surface_reconstruction_delaunay(f, mesh, NP::mesher(Mesher::mesh_3).report(&rep)));
    expect_closed_manifold(mesh, 2);
    const Mesh_errors e = compare(mesh, in);
    EXPECT_LE(e.hausdorff, 0.01);
    if (run == 0) v0 = num_vertices(mesh);
    std::printf("Mesh_3 run %d: V=%zu (first %zu) evals %zu mesh %.2fs\n", run, rep.number_of_vertices, v0,
                rep.evaluations, rep.mesh_seconds);
  }
}

TEST(Reconstruction, SurfaceMesherDeterministicWithSeed)
{
  const Input in = make_input("torus", 2000);
  const Function f(APSS(in.samples, Length::spacings(6)));
  SM a, b;
  ASSERT_TRUE(CGAL::point_set_surface_reconstruction_delaunay(f, a, NP::facet_radius(6.0).random_seed(42)));
  CGAL::get_default_random() = CGAL::Random(7);  // disturb the global generator in between
  ASSERT_TRUE(CGAL::point_set_surface_reconstruction_delaunay(f, b, NP::facet_radius(6.0).random_seed(42)));
  ASSERT_EQ(num_vertices(a), num_vertices(b));
  ASSERT_EQ(num_faces(a), num_faces(b));
  // The same vertices and the same triangles.
  EXPECT_TRUE(sorted_triangles(a) == sorted_triangles(b));
}

// On a CGAL::Point_set_3 (issue 16), with an extra property: nlpss_surface_reconstruction_delaunay
// with `ps.parameters()` (CGAL's named parameters chain after it: `random_seed`) gives the mesh
// of the vector path. The package's parameters must start a chain, then
// `point_map(ps.point_map()).normal_map(ps.normal_map())`: the Mesh_3 variant that way (checked
// against the truth only: parallel Mesh_3 is not deterministic across runs).
// point_set_surface_reconstruction_delaunay on a local model built from the point set gives the
// mesh of the one built from the vector.
TEST(Reconstruction, PointSet3LikeVector)
{
  const Input in = make_input("sphere", 1500);
  CGAL::Point_set_3<Point, Vector> ps(true);
  auto label = ps.add_property_map<int>("label", -1).first;
  for (std::size_t i = 0; i < in.points.size(); ++i) label[*ps.insert(in.points[i].first, in.points[i].second)] = int(i);
  CGAL::NLPSS::Parameters fast;  // a small t0 and the interpolated evaluation: seconds of meshing
  fast.t0 = Length::spacings(8);
  fast.t1 = Length::spacings(2);
  fast.evaluation = CGAL::NLPSS::Evaluation::interpolated;

  SM m_ps, m_v;
  ASSERT_TRUE(CGAL::nlpss_surface_reconstruction_delaunay(ps, m_ps, ps.parameters().random_seed(1), fast));
  Reconstruction_report rep;
  ASSERT_TRUE(CGAL::nlpss_surface_reconstruction_delaunay(
      in.points, m_v, NP::report(&rep).point_map(point_map()).normal_map(normal_map()).random_seed(1), fast));
  const Mesh_errors e = compare(m_ps, in);
  print("sphere NLPSS Point_set_3", rep, e);
  expect_closed_manifold(m_ps, 2);
  EXPECT_LE(e.hausdorff, 0.01);
  EXPECT_TRUE(sorted_triangles(m_ps) == sorted_triangles(m_v));

  SM m3;
  ASSERT_TRUE(CGAL::nlpss_surface_reconstruction_mesh_3(
      ps, m3, NP::facet_radius(5.0).report(&rep).point_map(ps.point_map()).normal_map(ps.normal_map()), fast));
  const Mesh_errors e3 = compare(m3, in);
  print("sphere NLPSS Mesh_3 Point_set_3", rep, e3);
  EXPECT_EQ(rep.mesher, Mesher::mesh_3);
  expect_closed_manifold(m3, 2);
  // Parallel Mesh_3 varies from run to run: 0.72-0.94 % over 25 runs; the bound catches a
  // wrong mesh, not the spread.
  EXPECT_LE(e3.hausdorff, 0.015);

  const APSS apss_ps(ps, Length::spacings(6), ps.parameters()), apss_v(in.samples, Length::spacings(6));
  SM a, b;
  ASSERT_TRUE(CGAL::point_set_surface_reconstruction_delaunay(apss_ps, a, CGAL::parameters::random_seed(1)));
  ASSERT_TRUE(CGAL::point_set_surface_reconstruction_delaunay(apss_v, b, CGAL::parameters::random_seed(1)));
  EXPECT_GT(num_faces(a), 300u);
  EXPECT_TRUE(sorted_triangles(a) == sorted_triangles(b));

  // The point set is left as it was: its points, normals and labels.
  ASSERT_EQ(ps.size(), in.points.size());
  std::size_t changed = 0, k = 0;
  for (const auto i : ps) {
    changed += !(ps.point(i) == in.points[k].first) || !(ps.normal(i) == in.points[k].second) || label[i] != int(k);
    ++k;
  }
  EXPECT_EQ(changed, 0u);
}

TEST(Reconstruction, CancellationBothMeshers)
{
  const Input in = make_input("sphere", 2000);
  const Function f(APSS(in.samples, Length::spacings(6)));
  for (Mesher m : {Mesher::surface_mesher, Mesher::mesh_3}) {
    int calls = 0;
    const std::function<bool(double)> cb = [&](double) { return ++calls < 3; };
    SM mesh;
    Reconstruction_report rep;
    EXPECT_FALSE(CGAL::point_set_surface_reconstruction_delaunay(f, mesh, NP::mesher(m).report(&rep).callback(cb)));
    EXPECT_TRUE(rep.cancelled);
    EXPECT_EQ(num_faces(mesh), 0u);
    std::printf("cancelled %s after %zu evaluations, %.3fs\n", m == Mesher::mesh_3 ? "Mesh_3" : "Surface_mesher",
                rep.evaluations, rep.mesh_seconds);
  }
  // During the construction of the NLPSS.
  SM mesh;
  Reconstruction_report rep;
  const std::function<bool(double)> stop = [](double) { return false; };
  EXPECT_FALSE(CGAL::nlpss_surface_reconstruction_delaunay(
      in.points, mesh, NP::report(&rep).point_map(point_map()).normal_map(normal_map()).callback(stop)));
  EXPECT_TRUE(rep.cancelled);
}

// Normals not consistently oriented (issue 16): the reconstruction throws the sample set's
// Inconsistent_normal_orientation; with NLPSS::parameters::reorient_normals(true) chained with
// the reconstruction's parameters it builds the surface (stopped by the callback at 40%, after
// the construction: the meshing itself is the other tests').
TEST(Reconstruction, InconsistentNormalsThrowUnlessReoriented)
{
  Input in = make_input("sphere", 2000);
  Rng rng(4);
  for (auto& p : in.points)
    if (rng.uniform() < 0.5) p.second = -p.second;
  SM mesh;
  EXPECT_THROW(CGAL::nlpss_surface_reconstruction_delaunay(in.points, mesh, NP::facet_radius(3.0).point_map(point_map()).normal_map(normal_map())),
               CGAL::NLPSS::Inconsistent_normal_orientation);
  Reconstruction_report rep;
  double reached = 0;
  const std::function<bool(double)> stop_at_meshing = [&](double f) { reached = f; return f < 0.4; };
  EXPECT_FALSE(CGAL::nlpss_surface_reconstruction_delaunay(
      in.points, mesh,
      NP::reorient_normals(true).facet_radius(3.0).report(&rep).point_map(point_map()).normal_map(normal_map()).callback(stop_at_meshing)));
  EXPECT_TRUE(rep.cancelled);
  EXPECT_EQ(reached, 0.4);
  EXPECT_EQ(num_faces(mesh), 0u);
}
