// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Kernels beyond Epick and Simple_cartesian<double> (issue 16, item 8): the free functions,
// the operator, a local model, the implicit function and the reconstruction instantiated with
// an exact kernel (Epeck) and with float data (Simple_cartesian<float>), as a CGAL user with an
// exact kernel or float scans does. The package computes in double from CGAL::to_double of the
// input, so every result must be that of Epick on the same values: bit-for-bit for Epeck (the
// inputs are doubles), and for float data bit-for-bit after rounding to float the Epick result
// on the float values.
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/APSS_surface_3.h>
#include <CGAL/Non_local_point_set_surface_3.h>
#include <CGAL/Point_set_surface_implicit_function_3.h>
#include <CGAL/nlpss_point_set_processing.h>
#include <CGAL/nlpss_surface_reconstruction_delaunay.h>
#include <CGAL/point_set_surface_projection.h>

#include <gtest/gtest.h>
#include <nlpss_test_shapes.h>

#include <algorithm>
#include <array>
#include <map>
#include <string>
#include <vector>

namespace {

using Tag = CGAL::Parallel_if_available_tag;
using CGAL::NLPSS::Length;
using CGAL::NLPSS::Parameters;

// The input of every run: samples and query points near the surface, as doubles.
struct Input
{
  nlpss_test::Point_list points;
  std::vector<std::array<double, 3>> queries;
};

const Input& input()
{
  static const Input in = [] {
    Input r;
    const nlpss_test::Mesh shape = nlpss_test::make_shape("bumpy_sphere");
    r.points = nlpss_test::sample(shape, 1500, 0.005 * nlpss_test::bbox_diagonal(shape), 5);
    for (std::size_t i = 0; i < r.points.size(); i += 97)
      for (double o : {-0.03, 0.0, 0.05}) {
        const auto& p = r.points[i];
        r.queries.push_back({p.first.x() + o * p.second.x(), p.first.y() + o * p.second.y(), p.first.z() + o * p.second.z()});
      }
    return r;
  }();
  return in;
}

// Through memory: GCC 12.2 at -O2 and -O3 folds a vectorised double -> float -> double
// conversion to the identity (wrong code: the loops of rounded_to_float() below were left
// partly or wholly unrounded).
double as_float(double x)
{
  volatile float f = float(x);
  return f;
}

// The input with every coordinate rounded to float: what float data is, in doubles.
Input rounded_to_float(const Input& in)
{
  Input r = in;
  for (auto& p : r.points) {
    p.first = nlpss_test::Point(as_float(p.first.x()), as_float(p.first.y()), as_float(p.first.z()));
    p.second = nlpss_test::Vector(as_float(p.second.x()), as_float(p.second.y()), as_float(p.second.z()));
  }
  for (auto& q : r.queries)
    for (double& x : q) x = as_float(x);
  return r;
}

// Everything a run computes, as doubles: the kernel's numbers (CGAL::to_double of FT, points,
// vectors) apart from the plain doubles the package returns, and mesh vertices with their
// normals (in any order).
struct Results
{
  std::map<std::string, std::vector<double>> kernel, plain;
  std::map<std::string, std::vector<std::array<double, 6>>> meshes;

  template <class T>
  void add3(const std::string& name, const T& p)
  {
    auto& v = kernel[name];
    v.push_back(CGAL::to_double(p.x()));
    v.push_back(CGAL::to_double(p.y()));
    v.push_back(CGAL::to_double(p.z()));
  }
  template <class Range>
  void add_points(const std::string& name, const Range& points)
  {
    for (const auto& p : points) {
      add3(name + " point", p.first);
      add3(name + " normal", p.second);
    }
  }
  template <class Mesh>
  void add_mesh(const std::string& name, const Mesh& m)
  {
    using Vector = typename CGAL::Kernel_traits<typename Mesh::Point>::Kernel::Vector_3;
    const auto normals = m.template property_map<typename Mesh::Vertex_index, Vector>("v:normal");
    EXPECT_TRUE(normals.second) << name;
    if (!normals.second) return;
    for (const auto v : vertices(m)) {
      const auto& p = m.point(v);
      const Vector& n = normals.first[v];
      meshes[name].push_back({CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()),
                              CGAL::to_double(n.x()), CGAL::to_double(n.y()), CGAL::to_double(n.z())});
    }
    plain[name + " faces"].push_back(double(m.number_of_faces()));
  }
};

// The Epick results on float data, as float data gets them.
Results rounded_to_float(Results r)
{
  for (auto& kv : r.kernel)
    for (double& x : kv.second) x = as_float(x);
  for (auto& kv : r.meshes)
    for (auto& a : kv.second)
      for (double& x : a) x = as_float(x);
  return r;
}

template <class K>
Results run(const Input& in)
{
  using Point = typename K::Point_3;
  using Vector = typename K::Vector_3;
  using Pwn = std::pair<Point, Vector>;
  using NLPSS = CGAL::Non_local_point_set_surface_3<K>;
  Results r;
  std::vector<Pwn> points;
  for (const auto& p : in.points)
    points.emplace_back(Point(p.first.x(), p.first.y(), p.first.z()), Vector(p.second.x(), p.second.y(), p.second.z()));
  std::vector<Point> queries;
  for (const auto& q : in.queries) queries.emplace_back(q[0], q[1], q[2]);
  const auto np = CGAL::parameters::point_map(CGAL::First_of_pair_property_map<Pwn>())
                      .normal_map(CGAL::Second_of_pair_property_map<Pwn>());

  // The free functions building their own operator (over K's points).
  {
    std::vector<Pwn> p = points;
    const auto res = CGAL::nlpss_smooth_point_set<Tag>(p, Parameters(), np);
    EXPECT_TRUE(res);
    EXPECT_GT(res.moved, 9 * p.size() / 10);
    r.add_points("smooth (parameters)", p);
  }
  // The operator and its kernel-typed interface.
  const NLPSS s(points, Parameters(), np);
  r.plain["spacing, h"] = {s.samples().average_spacing(), s.h()};
  for (const Point& q : queries) {
    r.kernel["NLPSS f(q)"].push_back(CGAL::to_double(s(q)));
    r.add3("NLPSS project(q)", s.project(q));
  }
  {
    std::vector<Pwn> f = points, e = points, kept = points;
    EXPECT_TRUE(CGAL::nlpss_smooth_point_set<Tag>(f, s, np));
    EXPECT_TRUE(CGAL::nlpss_enhance_point_set<Tag>(e, s, 2.0, np));
    kept.erase(CGAL::nlpss_remove_outliers<Tag>(kept, s, np.threshold_percent(5)), kept.end());
    r.add_points("smooth (operator)", f);
    r.add_points("enhance", e);
    r.add_points("remove outliers", kept);
    r.plain["outlier scores"] = CGAL::nlpss_outlier_scores<Tag>(s);
  }
  // A local model and the projection onto it.
  const CGAL::APSS_surface_3<K> apss(points, Length::spacings(6), np);
  for (const Point& q : queries) {
    r.kernel["APSS f(q)"].push_back(CGAL::to_double(apss(q)));
    r.add3("APSS project(q)", apss.project(q));
    r.add3("APSS normal(q)", apss.normal(q));
  }
  {
    std::vector<Pwn> p = points;
    EXPECT_TRUE(CGAL::project_onto_point_set_surface<Tag>(p, apss, np));
    r.add_points("project onto APSS", p);
  }
  // The implicit function of the NLPSS.
  const CGAL::Point_set_surface_implicit_function_3<NLPSS> fn(s);
  for (const Point& q : queries) {
    r.kernel["implicit f(q)"].push_back(CGAL::to_double(fn(q)));
    r.add3("implicit gradient(q)", fn.gradient(q));
    r.add3("implicit normal(q)", fn.normal(q));
  }
  const auto sphere = fn.bounding_sphere();
  r.add3("bounding sphere centre", sphere.center());
  r.kernel["bounding sphere squared radius"].push_back(CGAL::to_double(sphere.squared_radius()));
  r.add3("inner point", fn.get_inner_point());
  EXPECT_LT(CGAL::to_double(fn(fn.get_inner_point())), 0);

  // Reconstruction into a Surface_mesh of K's points: in one call (a small t0 and the
  // interpolated evaluation keep the meshing short), and of the local model.
  using Mesh = CGAL::Surface_mesh<Point>;
  Parameters fast;
  fast.t0 = Length::spacings(8);
  fast.t1 = Length::spacings(2);
  fast.evaluation = CGAL::NLPSS::Evaluation::interpolated;
  Mesh m, a;
  EXPECT_TRUE(CGAL::nlpss_surface_reconstruction_delaunay(points, m, np.random_seed(1), fast));
  EXPECT_GT(m.number_of_faces(), 300u);
  EXPECT_TRUE(CGAL::is_closed(m));
  r.add_mesh("nlpss_surface_reconstruction_delaunay", m);
  EXPECT_TRUE(CGAL::point_set_surface_reconstruction_delaunay(apss, a, CGAL::parameters::random_seed(1)));
  EXPECT_GT(a.number_of_faces(), 300u);
  r.add_mesh("point_set_surface_reconstruction_delaunay", a);
  return r;
}

template <class T>
std::size_t differences(const std::vector<T>& a, const std::vector<T>& b)
{
  std::size_t d = a.size() > b.size() ? a.size() - b.size() : b.size() - a.size();
  for (std::size_t i = 0; i < (std::min)(a.size(), b.size()); ++i) d += !(a[i] == b[i]);
  return d;
}

void expect_same(const Results& a, const Results& b)
{
  auto same_keys = [](const auto& x, const auto& y) {
    if (x.size() != y.size()) return false;
    return std::equal(x.begin(), x.end(), y.begin(), [](const auto& u, const auto& v) { return u.first == v.first; });
  };
  ASSERT_TRUE(same_keys(a.kernel, b.kernel));
  ASSERT_TRUE(same_keys(a.plain, b.plain));
  ASSERT_TRUE(same_keys(a.meshes, b.meshes));
  for (const auto& kv : a.kernel) {
    EXPECT_FALSE(kv.second.empty()) << kv.first;
    EXPECT_EQ(differences(kv.second, b.kernel.at(kv.first)), 0u) << kv.first;
  }
  for (const auto& kv : a.plain) EXPECT_EQ(differences(kv.second, b.plain.at(kv.first)), 0u) << kv.first;
  for (const auto& kv : a.meshes) {
    auto x = kv.second, y = b.meshes.at(kv.first);
    std::sort(x.begin(), x.end());
    std::sort(y.begin(), y.end());
    EXPECT_EQ(differences(x, y), 0u) << kv.first;
  }
}

} // namespace

TEST(Kernels, EpeckGivesTheEpickResults)
{
  expect_same(run<CGAL::Epeck>(input()), run<CGAL::Epick>(input()));
}

TEST(Kernels, FloatDataGivesTheEpickResultsRoundedToFloat)
{
  const Input in = rounded_to_float(input());
  expect_same(run<CGAL::Simple_cartesian<float>>(input()), rounded_to_float(run<CGAL::Epick>(in)));
}
