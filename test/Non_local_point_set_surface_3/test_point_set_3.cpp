// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// A CGAL user's path (issue 16, item 2): every point set processing function of the package on
// a CGAL::Point_set_3 through `ps.parameters()`, the way CGAL users load scans
// (`CGAL::IO::read_point_set`, its normal map, its extra properties; the reconstruction on a
// Point_set_3: Reconstruction.PointSet3LikeVector in test_reconstruction.cpp). The results must be
// bit-for-bit those of the std::vector<std::pair<Point, Vector>> path on the same samples, and
// the extra properties (an int and a float) must follow their points.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Point_set_3.h>
#include <CGAL/Point_set_3/IO.h>
#include <CGAL/nlpss_point_set_processing.h>
#include <CGAL/point_set_surface_projection.h>

#include <gtest/gtest.h>
#include <nlpss_test_shapes.h>

#include <algorithm>
#include <sstream>
#include <tuple>

namespace {

using Kernel = CGAL::Epick;
using P = Kernel::Point_3;
using V = Kernel::Vector_3;
using Point_set = CGAL::Point_set_3<P, V>;
using Pwn = std::pair<P, V>;
using Pwn_list = std::vector<Pwn>;
using NLPSS = CGAL::Non_local_point_set_surface_3<Kernel>;
using CGAL::NLPSS::Length;
using CGAL::NLPSS::Parameters;
using Tag = CGAL::Parallel_if_available_tag;

auto pwn_np()
{
  return CGAL::parameters::point_map(CGAL::First_of_pair_property_map<Pwn>())
      .normal_map(CGAL::Second_of_pair_property_map<Pwn>());
}

constexpr std::size_t number_of_outliers = 10;

// 1000 noisy samples of the bumpy sphere (sigma 0.5% of the diagonal, jet normals), then 10
// outliers: every 100th sample pushed 0.2 (about 2 spacings) along its normal.
const Pwn_list& input()
{
  static const Pwn_list points = [] {
    const nlpss_test::Mesh shape = nlpss_test::make_shape("bumpy_sphere");
    const nlpss_test::Point_list s = nlpss_test::sample(shape, 1000, 0.005 * nlpss_test::bbox_diagonal(shape), 7);
    Pwn_list v;
    for (const auto& p : s) v.emplace_back(P(p.first.x(), p.first.y(), p.first.z()), V(p.second.x(), p.second.y(), p.second.z()));
    for (std::size_t k = 0; k < number_of_outliers; ++k) {
      Pwn& q = v[100 * k];
      q.first = q.first + 0.2 * q.second / std::sqrt(q.second.squared_length());
    }
    return v;
  }();
  return points;
}

// The operator of the vector path over input(), built once.
const NLPSS& vector_operator()
{
  static const NLPSS s(input(), Parameters(), pwn_np());
  return s;
}

float intensity_of(int label) { return 0.25f + 0.001f * float(label % 977); }

// The samples in a Point_set_3 with normals and two extra properties: "label" (int, the index
// in `v`) and "intensity" (float, a function of the label).
Point_set make_point_set(const Pwn_list& v)
{
  Point_set ps(true);
  auto label = ps.add_property_map<int>("label", -1).first;
  auto intensity = ps.add_property_map<float>("intensity", 0.f).first;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const auto it = ps.insert(v[i].first, v[i].second);
    label[*it] = int(i);
    intensity[*it] = intensity_of(int(i));
  }
  return ps;
}

// Points and normals in iteration order.
Pwn_list contents(const Point_set& ps)
{
  Pwn_list v;
  for (const auto i : ps) v.emplace_back(ps.point(i), ps.normal(i));
  return v;
}

// The number of samples whose point or normal differ (bit-for-bit), or that are missing.
std::size_t differences(const Point_set& ps, const Pwn_list& v)
{
  const Pwn_list c = contents(ps);
  std::size_t d = c.size() > v.size() ? c.size() - v.size() : v.size() - c.size();
  for (std::size_t i = 0; i < (std::min)(c.size(), v.size()); ++i)
    if (!(c[i].first == v[i].first) || !(c[i].second == v[i].second)) ++d;
  return d;
}

// The labels in iteration order.
std::vector<int> labels(const Point_set& ps)
{
  const auto label = ps.property_map<int>("label");
  EXPECT_TRUE(label.second);
  std::vector<int> l;
  if (label.second)
    for (const auto i : ps) l.push_back(label.first[i]);
  return l;
}

// The extra properties followed their points: labels in iteration order are `expected`, and
// every intensity is that of its label.
void expect_properties(const Point_set& ps, const std::vector<int>& expected)
{
  EXPECT_EQ(labels(ps), expected);
  const auto intensity = ps.property_map<float>("intensity");
  ASSERT_TRUE(intensity.second);
  const auto label = ps.property_map<int>("label").first;
  std::size_t wrong = 0;
  for (const auto i : ps)
    if (intensity.first[i] != intensity_of(label[i])) ++wrong;
  EXPECT_EQ(wrong, 0u);
}

std::vector<int> iota_labels(std::size_t n)
{
  std::vector<int> l(n);
  for (std::size_t i = 0; i < n; ++i) l[i] = int(i);
  return l;
}

std::size_t moved(const Point_set& ps, const Pwn_list& before)
{
  std::size_t m = 0;
  std::size_t k = 0;
  for (const auto i : ps) m += !(ps.point(i) == before[k++].first);
  return m;
}

} // namespace

// The call of the issue, `nlpss_smooth_point_set<Sequential_tag>(ps, prm, ps.parameters())`.
TEST(Point_set_3, SmoothWithItsParametersMatchesVectorPath)
{
  Point_set ps = make_point_set(input());
  Pwn_list v = input();
  const auto r_ps = CGAL::nlpss_smooth_point_set<CGAL::Sequential_tag>(ps, Parameters(), ps.parameters());
  const auto r_v = CGAL::nlpss_smooth_point_set<CGAL::Sequential_tag>(v, Parameters(), pwn_np());
  ASSERT_TRUE(r_ps);
  ASSERT_TRUE(r_v);
  EXPECT_EQ(r_ps.moved, r_v.moved);
  EXPECT_EQ(r_ps.held_back(), r_v.held_back());
  EXPECT_GT(moved(ps, input()), 9 * input().size() / 10);  // it did filter
  EXPECT_EQ(differences(ps, v), 0u);
  expect_properties(ps, iota_labels(input().size()));
}

// The one-call enhancement (the operator built inside) with a number and `ps.parameters()`.
TEST(Point_set_3, EnhanceWithItsParametersMatchesVectorPath)
{
  Point_set ps = make_point_set(input());
  Pwn_list v = input();
  const auto r_ps = CGAL::nlpss_enhance_point_set<Tag>(ps, Parameters(), 2.0, ps.parameters());
  const auto r_v = CGAL::nlpss_enhance_point_set<Tag>(v, Parameters(), 2.0, pwn_np());
  ASSERT_TRUE(r_ps);
  ASSERT_TRUE(r_v);
  EXPECT_EQ(r_ps.moved, r_v.moved);
  EXPECT_EQ(r_ps.held_back(), r_v.held_back());
  EXPECT_GT(moved(ps, input()), 9 * input().size() / 10);
  EXPECT_EQ(differences(ps, v), 0u);
  expect_properties(ps, iota_labels(input().size()));
}

// An operator built from the point set (range constructor), reused for filtering and for
// enhancement with a number and with a per-point beta stored as a property of the point set.
TEST(Point_set_3, OperatorFromPointSetFilterAndEnhance)
{
  const Point_set ps0 = make_point_set(input());
  const NLPSS s_ps(ps0, Parameters(), ps0.parameters());
  const NLPSS& s_v = vector_operator();
  ASSERT_EQ(s_ps.samples().size(), input().size());
  EXPECT_EQ(s_ps.h(), s_v.h());

  {
    Point_set ps = make_point_set(input());
    Pwn_list v = input();
    ASSERT_TRUE(CGAL::nlpss_smooth_point_set<Tag>(ps, s_ps, ps.parameters()));
    ASSERT_TRUE(CGAL::nlpss_smooth_point_set<Tag>(v, s_v, pwn_np()));
    EXPECT_EQ(differences(ps, v), 0u);
    expect_properties(ps, iota_labels(v.size()));
  }
  {
    Point_set ps = make_point_set(input());
    Pwn_list v = input();
    ASSERT_TRUE(CGAL::nlpss_enhance_point_set<Tag>(ps, s_ps, 2.0, ps.parameters()));
    ASSERT_TRUE(CGAL::nlpss_enhance_point_set<Tag>(v, s_v, 2.0, pwn_np()));
    EXPECT_EQ(differences(ps, v), 0u);
    expect_properties(ps, iota_labels(v.size()));
  }
  {
    // beta_i = 0, 1 or 2 by label, as a "beta" property of the point set, and in a tuple.
    Point_set ps = make_point_set(input());
    auto beta = ps.add_property_map<double>("beta", 0.0).first;
    const auto label = ps.property_map<int>("label").first;
    for (const auto i : ps) beta[i] = double(label[i] % 3);
    using Tuple = std::tuple<P, V, double>;
    std::vector<Tuple> v;
    for (std::size_t i = 0; i < input().size(); ++i) v.emplace_back(input()[i].first, input()[i].second, double(i % 3));
    const auto tuple_np = CGAL::parameters::point_map(CGAL::Nth_of_tuple_property_map<0, Tuple>())
                              .normal_map(CGAL::Nth_of_tuple_property_map<1, Tuple>());
    ASSERT_TRUE(CGAL::nlpss_enhance_point_set<Tag>(ps, s_ps, beta, ps.parameters()));
    ASSERT_TRUE(CGAL::nlpss_enhance_point_set<Tag>(v, s_v, CGAL::Nth_of_tuple_property_map<2, Tuple>(), tuple_np));
    Pwn_list w;
    for (const auto& t : v) w.emplace_back(std::get<0>(t), std::get<1>(t));
    EXPECT_EQ(differences(ps, w), 0u);
    expect_properties(ps, iota_labels(v.size()));
    // beta = 0 gives S_t0, 1 filtering, 2 enhancement: three different results.
    Point_set f = make_point_set(input());
    ASSERT_TRUE(CGAL::nlpss_smooth_point_set<Tag>(f, s_ps, f.parameters()));
    std::size_t same_as_filtering[3] = {0, 0, 0};
    for (const auto i : ps) same_as_filtering[label[i] % 3] += ps.point(i) == f.point(i);
    EXPECT_LT(same_as_filtering[0], input().size() / 30);
    EXPECT_EQ(same_as_filtering[1], (input().size() + 1) / 3);
    EXPECT_LT(same_as_filtering[2], input().size() / 30);
  }

  const std::vector<double> score_ps = CGAL::nlpss_outlier_scores<Tag>(s_ps);
  const std::vector<double> score_v = CGAL::nlpss_outlier_scores<Tag>(s_v);
  ASSERT_EQ(score_ps.size(), input().size());
  EXPECT_TRUE(score_ps == score_v);
}

// The CGAL idiom on a Point_set_3: the removed points are moved to the end and marked removed
// with `ps.remove(first, ps.end())`, then erased with `collect_garbage()`; the kept points keep
// their order and their properties.
TEST(Point_set_3, RemoveOutliersThenCollectGarbage)
{
  Point_set ps = make_point_set(input());
  Pwn_list v = input();
  const auto first = CGAL::nlpss_remove_outliers<Tag>(ps, Parameters(), ps.parameters().threshold_percent(2));
  ps.remove(first, ps.end());
  EXPECT_EQ(ps.number_of_removed_points(), input().size() / 50);  // 2%
  // Before collect_garbage(): the removed ones are the garbage, the kept ones are iterated.
  std::vector<int> removed_labels;
  const auto label = ps.property_map<int>("label").first;
  for (auto it = ps.garbage_begin(); it != ps.garbage_end(); ++it) removed_labels.push_back(label[*it]);
  ps.collect_garbage();
  v.erase(CGAL::nlpss_remove_outliers<Tag>(v, Parameters(), pwn_np().threshold_percent(2)), v.end());
  ASSERT_EQ(ps.size(), v.size());
  EXPECT_EQ(ps.number_of_removed_points(), 0u);
  EXPECT_EQ(differences(ps, v), 0u);

  // The kept labels are the unflagged indices in increasing order; every injected outlier is
  // among the removed.
  const std::vector<char> flagged = CGAL::NLPSS::select_outliers(CGAL::nlpss_outlier_scores<Tag>(vector_operator()), 2, 0);
  std::vector<int> kept;
  for (std::size_t i = 0; i < flagged.size(); ++i)
    if (!flagged[i]) kept.push_back(int(i));
  expect_properties(ps, kept);
  std::sort(removed_labels.begin(), removed_labels.end());
  for (std::size_t k = 0; k < number_of_outliers; ++k)
    EXPECT_TRUE(std::binary_search(removed_labels.begin(), removed_labels.end(), int(100 * k))) << "outlier " << 100 * k;
}

// A point set that already has removed points (not collected): its range is the points not
// removed, in the order of its index array, which `remove()` permutes. Building, filtering and
// removing work on that range.
TEST(Point_set_3, PointSetWithGarbage)
{
  Point_set ps = make_point_set(input());
  for (std::size_t i = 5; i < input().size(); i += 301) ps.remove(Point_set::Index(i));
  const std::size_t garbage = ps.number_of_removed_points();
  ASSERT_EQ(garbage, (input().size() - 5 + 300) / 301);
  const Pwn_list range = contents(ps);
  const std::vector<int> range_labels = labels(ps);
  ASSERT_EQ(range.size(), input().size() - garbage);
  ASSERT_NE(range_labels, iota_labels(range.size()));  // the order did change

  const NLPSS s_ps(ps, Parameters(), ps.parameters());
  const NLPSS s_v(range, Parameters(), pwn_np());
  {
    Point_set f = ps;
    Pwn_list v = range;
    ASSERT_TRUE(CGAL::nlpss_smooth_point_set<Tag>(f, s_ps, f.parameters()));
    ASSERT_TRUE(CGAL::nlpss_smooth_point_set<Tag>(v, s_v, pwn_np()));
    EXPECT_EQ(differences(f, v), 0u);
    expect_properties(f, range_labels);
    EXPECT_EQ(f.number_of_removed_points(), garbage);
  }
  {
    Point_set f = ps;
    Pwn_list v = range;
    f.remove(CGAL::nlpss_remove_outliers<Tag>(f, s_ps, f.parameters().threshold_percent(1)), f.end());
    EXPECT_EQ(f.number_of_removed_points(), garbage + range.size() / 100);  // 1%
    f.collect_garbage();
    v.erase(CGAL::nlpss_remove_outliers<Tag>(v, s_v, pwn_np().threshold_percent(1)), v.end());
    EXPECT_EQ(differences(f, v), 0u);
    const std::vector<char> flagged = CGAL::NLPSS::select_outliers(CGAL::nlpss_outlier_scores<Tag>(s_v), 1, 0);
    std::vector<int> kept;
    for (std::size_t i = 0; i < flagged.size(); ++i)
      if (!flagged[i]) kept.push_back(range_labels[i]);
    expect_properties(f, kept);
  }
  {
    // Cancelled: nothing moves, end() is returned, removing [end, end) removes nothing.
    Point_set f = ps;
    const auto it = CGAL::nlpss_remove_outliers<Tag>(f, s_ps, f.parameters().callback([](double) { return false; }));
    EXPECT_TRUE(it == f.end());
    f.remove(it, f.end());
    EXPECT_EQ(f.number_of_removed_points(), garbage);
    EXPECT_EQ(differences(f, range), 0u);
  }
}

// project_onto_point_set_surface on a local model built from the point set.
TEST(Point_set_3, ProjectOntoLocalModel)
{
  Point_set ps = make_point_set(input());
  Pwn_list v = input();
  const CGAL::APSS_surface_3<Kernel> apss_ps(ps, Length::spacings(6), ps.parameters());
  const CGAL::APSS_surface_3<Kernel> apss_v(v, Length::spacings(6), pwn_np());
  ASSERT_TRUE(CGAL::project_onto_point_set_surface<Tag>(ps, apss_ps, ps.parameters()));
  ASSERT_TRUE(CGAL::project_onto_point_set_surface<Tag>(v, apss_v, pwn_np()));
  EXPECT_GT(moved(ps, input()), 9 * input().size() / 10);
  EXPECT_EQ(differences(ps, v), 0u);
  expect_properties(ps, iota_labels(v.size()));
}

// Through PLY as a user does: written with its properties, read back by read_PLY (normal map
// and extra properties recognised), filtered, written and read again.
TEST(Point_set_3, PlyRoundTripKeepsProperties)
{
  std::stringstream file;
  CGAL::IO::set_binary_mode(file);
  ASSERT_TRUE(CGAL::IO::write_PLY(file, make_point_set(input())));
  Point_set ps;
  ASSERT_TRUE(CGAL::IO::read_PLY(file, ps));
  ASSERT_TRUE(ps.has_normal_map());
  ASSERT_EQ(differences(ps, input()), 0u);
  expect_properties(ps, iota_labels(input().size()));

  ASSERT_TRUE(CGAL::nlpss_smooth_point_set<Tag>(ps, Parameters(), ps.parameters()));
  std::stringstream out;
  CGAL::IO::set_binary_mode(out);
  ASSERT_TRUE(CGAL::IO::write_PLY(out, ps));
  Point_set back;
  ASSERT_TRUE(CGAL::IO::read_PLY(out, back));
  Pwn_list v = input();
  ASSERT_TRUE(CGAL::nlpss_smooth_point_set<Tag>(v, Parameters(), pwn_np()));
  EXPECT_EQ(differences(back, v), 0u);
  expect_properties(back, iota_labels(v.size()));
}
