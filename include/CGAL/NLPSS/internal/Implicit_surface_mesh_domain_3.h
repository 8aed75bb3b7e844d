// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The Mesh_3 domain of an implicit surface f = 0 (inside where f < 0): CGAL's
// Labeled_mesh_domain_3, which knows only the sign of f, with three changes.
//  - Intersections of the Voronoi edges with the surface are found from the values of f
//    (regula falsi, Illinois variant, with a bisection safeguard) instead of bisection on its
//    sign: about 3 evaluations on a mesh's short edges instead of the 8-13 that bisection needs
//    to the same tolerance, and the point returned is within the same tolerance of a zero of f.
//  - The values at the ends of a segment are taken from a small per-thread cache: Mesh_3 asks
//    whether a segment crosses the surface and then where, and neighbouring facets share the
//    circumcentres of their cells.
//  - The initial points are found first on given segments (across the data, along the samples'
//    normals): Mesh_3 refines only the components it was seeded on, and its own segments from
//    the bounding box centre can all end on a small component near the centre (a thin part of
//    a noisy scan).
#ifndef CGAL_NLPSS_INTERNAL_IMPLICIT_SURFACE_MESH_DOMAIN_3_H
#define CGAL_NLPSS_INTERNAL_IMPLICIT_SURFACE_MESH_DOMAIN_3_H

#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <tuple>
#include <utility>
#include <vector>

namespace CGAL {
namespace NLPSS {
namespace internal {

/// A zero of g on [0, 1], given g(0) = g0 and g(1) = g1 on opposite sides of 0 (one < 0, the
/// other not): a t within tol / 2 of a sign change of g. Regula falsi, Illinois variant (an
/// end kept twice has its value halved), with bisection whenever three steps did not halve the
/// bracket: superlinear on a smooth g, never slower than three times bisection.
template <class G>
double zero_between(const G& g, double g0, double g1, double tol)
{
  const bool neg0 = g0 < 0;
  double lo = 0, hi = 1, g_lo = g0, g_hi = g1;
  double w1 = HUGE_VAL, w2 = HUGE_VAL, w3 = HUGE_VAL;  // the bracket's width before the last three steps
  int kept = 0;                                        // the end the last step kept (-1 lo, +1 hi)
  while (hi - lo >= tol) {
    const double w = hi - lo;
    double t = 0.5 * (lo + hi);
    if (w <= 0.5 * w3) {
      const double secant = lo - g_lo * w / (g_hi - g_lo);
      // Half the tolerance from the ends: a step that lands that close to the zero closes the
      // bracket with the next one.
      if ((std::isfinite)(secant)) t = (std::clamp)(secant, lo + 0.5 * tol, hi - 0.5 * tol);
    }
    w3 = w2;
    w2 = w1;
    w1 = w;
    const double gt = g(t);
    if ((gt < 0) == neg0) {
      lo = t; g_lo = gt;
      if (kept == +1) g_hi *= 0.5;
      kept = +1;
    } else {
      hi = t; g_hi = gt;
      if (kept == -1) g_lo *= 0.5;
      kept = -1;
    }
  }
  return 0.5 * (lo + hi);
}

/// A point of [a, b] within tol / 2 of a zero of f, given fa = f(a) and fb = f(b) on opposite
/// sides of 0. The same point whichever end is a: Surface_mesher orients the dual of a facet
/// by the cell it sees the facet from, which depends on the memory layout (bisection's
/// midpoints are symmetric, regula falsi's steps are not). The same point, too, for functions
/// that differ in their last bits (two builds of a surface from equal data, measured): the
/// zero is bracketed to tol / 2 and rounded to a grid of tol / 4 from a, as bisection's points
/// lie on a dyadic grid whatever the values.
template <class Point, class F>
Point zero_on_segment(Point a, Point b, double fa, double fb, double tol, const F& f)
{
  if (std::make_tuple(b.x(), b.y(), b.z()) < std::make_tuple(a.x(), a.y(), a.z())) {
    std::swap(a, b);
    std::swap(fa, fb);
  }
  const double length = std::sqrt(CGAL::to_double(CGAL::squared_distance(a, b)));
  const auto at = [&](double t) {
    return Point(a.x() + t * (b.x() - a.x()), a.y() + t * (b.y() - a.y()), a.z() + t * (b.z() - a.z()));
  };
  const double t = zero_between([&](double u) { return f(at(u)); }, fa, fb, 0.5 * tol / length);
  const double grid = 0.25 * tol / length;  // within 3 tol / 8 of the zero after rounding
  return at((std::min)(1.0, std::round(t / grid) * grid));
}

/// A function's values at the last 8 points it was evaluated at on the calling thread: the
/// meshers ask at the ends of a segment whether it crosses the surface and then where, and the
/// duals of neighbouring facets share their cells' circumcentres. Copies share the cache (they
/// stand for the same function).
class Recent_values
{
public:
  template <class F, class Point>
  double operator()(const F& f, const Point& p) const
  {
    thread_local Cache cache;
    if (cache.owner != m_id) cache = Cache{m_id};
    const double x = CGAL::to_double(p.x()), y = CGAL::to_double(p.y()), z = CGAL::to_double(p.z());
    for (const Entry& e : cache.entries)
      if (e.filled && e.x == x && e.y == y && e.z == z) return e.value;
    Entry& e = cache.entries[cache.next];
    cache.next = (cache.next + 1) % cache.entries.size();
    e = Entry{x, y, z, CGAL::to_double(f(p)), true};
    return e.value;
  }

private:
  struct Entry
  {
    double x = 0, y = 0, z = 0, value = 0;
    bool filled = false;
  };
  struct Cache
  {
    std::uint64_t owner = 0;
    std::array<Entry, 8> entries{};
    std::size_t next = 0;
  };
  static std::uint64_t next_id()
  {
    static std::atomic<std::uint64_t> id{0};
    return ++id;
  }
  std::uint64_t m_id = next_id();
};

template <class K>
class Implicit_surface_mesh_domain_3 : public CGAL::Labeled_mesh_domain_3<K>
{
public:
  using Base = CGAL::Labeled_mesh_domain_3<K>;
  using Point_3 = typename K::Point_3;
  using Segment_3 = typename K::Segment_3;
  using Ray_3 = typename K::Ray_3;
  using Line_3 = typename K::Line_3;
  using typename Base::Surface_patch;
  using typename Base::Intersection;
  using Function = std::function<double(const Point_3&)>;

  /// `base` is `Labeled_mesh_domain_3::create_implicit_mesh_domain(f, ...)` for the same `f`.
  Implicit_surface_mesh_domain_3(const Base& base, Function f, std::vector<Segment_3> seeds)
    : Base(base), m_f(std::move(f)), m_seeds(std::move(seeds))
  {}

  /// f(p), through the calling thread's cache of the last evaluated points.
  double value(const Point_3& p) const { return m_recent(m_f, p); }

  struct Do_intersect_surface
  {
    const Implicit_surface_mesh_domain_3& d;
    Surface_patch operator()(const Segment_3& s) const { return (*this)(s.source(), s.target()); }
    Surface_patch operator()(const Ray_3& r) const { return clipped(r); }
    Surface_patch operator()(const Line_3& l) const { return clipped(l); }

  private:
    Surface_patch operator()(const Point_3& a, const Point_3& b) const
    {
      const int la = label(d.value(a)), lb = label(d.value(b));
      if (la == lb) return Surface_patch();
      return Surface_patch(d.make_surface_index(la, lb));
    }
    template <class Query>
    Surface_patch clipped(const Query& q) const
    {
      const auto s = d.clip(q);
      return s ? (*this)(*s) : Surface_patch();
    }
  };
  Do_intersect_surface do_intersect_surface_object() const { return Do_intersect_surface{*this}; }

  struct Construct_intersection
  {
    const Implicit_surface_mesh_domain_3& d;
    Intersection operator()(const Segment_3& s) const { return (*this)(s.source(), s.target()); }
    Intersection operator()(const Ray_3& r) const { return clipped(r); }
    Intersection operator()(const Line_3& l) const { return clipped(l); }

  private:
    // A point of [a, b] within half the domain's error bound of a zero of f.
    Intersection operator()(const Point_3& a, const Point_3& b) const
    {
      const double fa = d.value(a), fb = d.value(b);
      const int la = label(fa), lb = label(fb);
      if (la == lb) return Intersection();
      const double tol = std::sqrt(CGAL::to_double(d.squared_error_bound_));
      const Point_3 x = zero_on_segment(a, b, fa, fb, tol, [&](const Point_3& p) { return d.value(p); });
      return Intersection(x, d.index_from_surface_patch_index(d.make_surface_index(la, lb)), 2);
    }
    template <class Query>
    Intersection clipped(const Query& q) const
    {
      const auto s = d.clip(q);
      return s ? (*this)(*s) : Intersection();
    }
  };
  Construct_intersection construct_intersection_object() const { return Construct_intersection{*this}; }

  struct Construct_initial_points
  {
    const Implicit_surface_mesh_domain_3& d;
    template <class OutputIterator>
    OutputIterator operator()(OutputIterator pts, const int n = 12) const
    {
      for (const auto& seg : d.m_seeds) {
        const auto patch = d.do_intersect_surface_object()(seg);
        if (!patch) continue;
        *pts++ = std::make_pair(std::get<0>(d.construct_intersection_object()(seg)), d.index_from_surface_patch_index(*patch));
      }
      return typename Base::Construct_initial_points(d)(pts, n);
    }
  };
  Construct_initial_points construct_initial_points_object() const { return Construct_initial_points{*this}; }

private:
  // A ray or a line clipped to the bounding box, as Labeled_mesh_domain_3 does.
  template <class Query>
  std::optional<Segment_3> clip(const Query& q) const
  {
    const auto c = CGAL::intersection(q, this->bbox_);
    if (c)
      if (const Segment_3* s = boost::get<Segment_3>(&*c)) return *s;
    return std::nullopt;
  }
  // As Implicit_to_labeling_function_wrapper: 1 inside (f < 0), 0 outside.
  static int label(double v) { return v < 0 ? 1 : 0; }

  Function m_f;
  std::vector<Segment_3> m_seeds;
  Recent_values m_recent;
};

} // namespace internal
} // namespace NLPSS
} // namespace CGAL

#endif // CGAL_NLPSS_INTERNAL_IMPLICIT_SURFACE_MESH_DOMAIN_3_H
