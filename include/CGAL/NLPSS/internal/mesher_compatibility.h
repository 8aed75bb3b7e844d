// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The one place that knows CGAL-version-specific mesher calls. A port to another CGAL touches
// only this file:
//  - Mesh_3 parameters are Boost.Parameter keywords up to 5.5 (`params::facet_angle = 25`)
//    and CGAL named parameters from 5.6 on (`params::facet_angle(25).facet_size(..)`,
//    CGAL PR #6642);
//  - Mesh_3's stop flag is the undocumented `Mesh_3_options::pointer_to_stop_atomic_boolean`
//    in 5.5 (checked between refinement steps); later versions are not verified here and
//    fall back to "no stop flag" (cancellation then waits for the end of the meshing);
//  - Surface_mesher (`make_surface_mesh`) is deprecated since 6.0: it is compiled only while
//    `CGAL_NLPSS_HAS_SURFACE_MESHER` is 1 (always before 6.0; from 6.0 on unless
//    `CGAL_NO_DEPRECATED_CODE` is defined).
#ifndef CGAL_NLPSS_INTERNAL_MESHER_COMPATIBILITY_H
#define CGAL_NLPSS_INTERNAL_MESHER_COMPATIBILITY_H

#include <CGAL/version.h>

#include <atomic>

#if CGAL_VERSION_NR < 1060000000 || !defined(CGAL_NO_DEPRECATED_CODE)
#  define CGAL_NLPSS_HAS_SURFACE_MESHER 1
#else
#  define CGAL_NLPSS_HAS_SURFACE_MESHER 0
#endif

#if CGAL_VERSION_NR >= 1050600000
#  define CGAL_NLPSS_MESH_3_NAMED_PARAMETERS 1
#else
#  define CGAL_NLPSS_MESH_3_NAMED_PARAMETERS 0
#endif

// Whether Mesh_3 can be stopped from the outside (verified with CGAL 5.5.1 only).
#if CGAL_VERSION_NR < 1050600000 && !defined(CGAL_NO_ATOMIC)
#  define CGAL_NLPSS_MESH_3_HAS_STOP_FLAG 1
#else
#  define CGAL_NLPSS_MESH_3_HAS_STOP_FLAG 0
#endif

#if CGAL_NLPSS_HAS_SURFACE_MESHER
#  include <CGAL/Surface_mesh_default_triangulation_3.h>
#  include <CGAL/Surface_mesh_complex_2_in_triangulation_3.h>
#  include <CGAL/Surface_mesh_default_criteria_3.h>
#  include <CGAL/Implicit_surface_3.h>
#  include <CGAL/make_surface_mesh.h>
#  include <CGAL/IO/facets_in_complex_2_to_triangle_mesh.h>
#endif

#include <CGAL/NLPSS/internal/Implicit_surface_mesh_domain_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/make_mesh_3.h>
#include <CGAL/facets_in_complex_3_to_triangle_mesh.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Mesh_3/Dump_c3t3.h>

#include <string>

namespace CGAL {
namespace NLPSS {
namespace internal {

/// Topology requested from the meshers.
enum class Mesh_topology { manifold, manifold_with_boundary, non_manifold };

/*
  Both meshers refine a facet for as long as a criterion calls it bad, and Delaunay refinement
  is known to end only on a smooth surface. Where the zero set is not smooth, the angle
  criterion can keep refining around one point: the refinement points converge until two of
  them round to the same double, and the mesher stops with "is already inserted on surface".
  Measured with sequential Mesh_3 on 50 000 noisy samples of the fandisk: the facet refined at
  the error had its three vertices within 3e-16 of each other, the angle criterion called it
  bad, and the point was 0.65 (45 % of the diagonal) from the data, on a spurious sheet of the
  implicit function's far field as it was then (tangent planes); with this rule the run meshed
  (closed, face RMS 1.09 x the filtered samples'). So no facet whose surface Delaunay ball is smaller than `min_radius` is
  refined: below the bisection tolerance the oracle cannot place a point anyway, and where the
  radius is below the distance bound no criterion but the angle can call a facet bad (the
  facet's circumcentre is within that radius of the ball's centre).
  Not covered: Mesh_3's manifold rule refines the largest facet at a non-manifold vertex or
  edge without asking the criteria (in parallel Mesh_3 always, sequentially once they are met),
  and it failed the same way there (the fandisk in parallel Mesh_3, before the far field
  became a winding number).
*/
template <class Point>
bool surface_delaunay_ball_below(const Point& vertex, const Point& ball_center, double squared_min_radius)
{
  return CGAL::to_double(CGAL::squared_distance(vertex, ball_center)) < squared_min_radius;
}

#if CGAL_NLPSS_HAS_SURFACE_MESHER
// ---- Surface_mesher ---------------------------------------------------------------------

/// Surface_mesher's default criteria, with no refinement of facets whose surface Delaunay
/// ball is smaller than a minimal radius (see `surface_delaunay_ball_below()`).
template <class Tr>
class Surface_mesher_criteria_3 : public CGAL::Surface_mesh_default_criteria_3<Tr>
{
  using Base = CGAL::Surface_mesh_default_criteria_3<Tr>;
  double m_squared_min_radius;

public:
  using typename Base::FT;
  using typename Base::Quality;
  using typename Base::Facet;
  Surface_mesher_criteria_3(FT angle, FT radius, FT distance, double min_radius)
    : Base(angle, radius, distance), m_squared_min_radius(min_radius * min_radius) {}

  bool is_bad(const Facet& f, Quality& q) const
  {
    const bool bad = Base::is_bad(f, q);  // q is also wanted for facets that are not bad
    return bad && !surface_delaunay_ball_below(f.first->vertex((f.second + 1) & 3)->point(),
                                               f.first->get_facet_surface_center(f.second), m_squared_min_radius);
  }
};

/// The triangulation used by `make_surface_mesh` for the kernel K.
template <class K>
using Surface_mesher_triangulation_3 =
    typename Surface_mesher::Surface_mesh_default_triangulation_3_generator<K>::Type;

/// Implicit_surface_3's oracle, with the intersections found as by the Mesh_3 domain (see
/// Implicit_surface_mesh_domain_3.h): from the values of f (`zero_between()`, to the same
/// tolerance as CGAL's bisection on the sign), the ends' values through `Recent_values`.
template <class GT, class Surface>
class Surface_mesher_oracle_3 : public CGAL::Surface_mesher::Implicit_surface_oracle_3<GT, Surface>
{
  using Point_3 = typename GT::Point_3;
  using Clip = typename CGAL::Surface_mesher::Sphere_oracle_3<GT>::Intersect_3;
  static_assert(!CGAL::has_set_on_surface<Point_3>::value, "points that carry their surface are not supported");

public:
  class Intersect_3
  {
    const Surface_mesher_oracle_3& o;

  public:
    explicit Intersect_3(const Surface_mesher_oracle_3& oracle) : o(oracle) {}
    CGAL::Object operator()(const Surface& surface, const typename GT::Segment_3& s) const
    {
      Point_3 a = s.source(), b = s.target();
      if ((o.value(surface, a) < 0) == (o.value(surface, b) < 0)) return CGAL::Object();
      if (!clip().clip_segment(surface.bounding_sphere(), a, b)) return CGAL::Object();
      return on(surface, a, b);
    }
    CGAL::Object operator()(const Surface& surface, const typename GT::Ray_3& r) const
    {
      Point_3 a, b;
      return clip().clip_ray(surface.bounding_sphere(), r, a, b) ? on(surface, a, b) : CGAL::Object();
    }
    CGAL::Object operator()(const Surface& surface, const typename GT::Line_3& l) const
    {
      Point_3 a, b;
      return clip().clip_line(surface.bounding_sphere(), l, a, b) ? on(surface, a, b) : CGAL::Object();
    }

  private:
    static Clip clip() { return CGAL::Surface_mesher::Sphere_oracle_3<GT>().intersect_3_object(); }
    CGAL::Object on(const Surface& surface, const Point_3& a, const Point_3& b) const
    {
      const double fa = o.value(surface, a), fb = o.value(surface, b);
      if ((fa < 0) == (fb < 0)) return CGAL::Object();
      const double tol = std::sqrt(CGAL::to_double(surface.squared_error_bound()));
      return CGAL::make_object(zero_on_segment(a, b, fa, fb, tol, [&](const Point_3& p) { return o.value(surface, p); }));
    }
  };
  Intersect_3 intersect_3_object() const { return Intersect_3(*this); }

private:
  double value(const Surface& surface, const Point_3& p) const { return m_recent(surface, p); }
  Recent_values m_recent;
};

/*
  Meshes the zero level of `f` inside `sphere` with Surface_mesher into `c2t3`.
  `absolute_error` is the tolerance of the intersections (Implicit_surface_3 takes it relative
  to the sphere radius); no facet whose surface Delaunay ball is smaller than `min_radius` is refined.
  Returns the number of vertices of the triangulation.
*/
template <class C2T3, class Function, class Sphere>
std::size_t surface_mesher_make_mesh(C2T3& c2t3, const Function& f, const Sphere& sphere,
                                     double absolute_error, double angle, double radius, double distance,
                                     double min_radius, Mesh_topology topology, int initial_points)
{
  using Tr = typename C2T3::Triangulation;
  using GT = typename Tr::Geom_traits;
  using FT = typename GT::FT;
  using Point = typename GT::Point_3;
  using Surface = CGAL::Implicit_surface_3<GT, std::function<FT(Point)>>;
  const double R = std::sqrt(CGAL::to_double(sphere.squared_radius()));
  std::function<FT(Point)> fn = [f](const Point& p) { return FT(f(p)); };
  const Surface surface{fn, typename GT::Sphere_3(sphere.center(), sphere.squared_radius()), FT(absolute_error / R)};
  const Surface_mesher_criteria_3<Tr> criteria{FT(angle), FT(radius), FT(distance), min_radius};
  const Surface_mesher_oracle_3<GT, Surface> oracle;
  switch (topology) {
  case Mesh_topology::manifold:
    CGAL::make_surface_mesh(c2t3, surface, oracle, criteria, CGAL::Manifold_tag(), initial_points); break;
  case Mesh_topology::manifold_with_boundary:
    CGAL::make_surface_mesh(c2t3, surface, oracle, criteria, CGAL::Manifold_with_boundary_tag(), initial_points); break;
  case Mesh_topology::non_manifold:
    CGAL::make_surface_mesh(c2t3, surface, oracle, criteria, CGAL::Non_manifold_tag(), initial_points); break;
  }
  return c2t3.triangulation().number_of_vertices();
}

template <class C2T3, class TriangleMesh>
void surface_mesher_output(const C2T3& c2t3, TriangleMesh& mesh)
{
  CGAL::facets_in_complex_2_to_triangle_mesh(c2t3, mesh);
}
#endif // CGAL_NLPSS_HAS_SURFACE_MESHER

// ---- Mesh_3 -----------------------------------------------------------------------------

/// Mesh_3's facet criteria, with no refinement of facets whose surface Delaunay ball is
/// smaller than a minimal radius (see `surface_delaunay_ball_below()`).
template <class Tr>
class Mesh_3_facet_criteria : public CGAL::Mesh_facet_criteria_3<Tr>
{
  using Base = CGAL::Mesh_facet_criteria_3<Tr>;
  double m_squared_min_radius;

public:
  using typename Base::Is_facet_bad;
  Mesh_3_facet_criteria(double angle, double radius, double distance, double min_radius)
    : Base(angle, radius, distance), m_squared_min_radius(min_radius * min_radius) {}

  Is_facet_bad operator()(const Tr& tr, const typename Tr::Facet& f) const
  {
    const auto& p = tr.geom_traits().construct_point_3_object()(tr.point(f.first, (f.second + 1) & 3));
    if (surface_delaunay_ball_below(p, f.first->get_facet_surface_center(f.second), m_squared_min_radius))
      return Is_facet_bad();
    return Base::operator()(tr, f);
  }
};

/// The Mesh_3 types for an implicit domain over kernel K.
template <class K, class ConcurrencyTag>
struct Mesh_3_types
{
  using Domain = Implicit_surface_mesh_domain_3<K>;
#ifdef CGAL_LINKED_WITH_TBB
  using Tag = ConcurrencyTag;
#else
  using Tag = CGAL::Sequential_tag;
#endif
  using Tr = typename CGAL::Mesh_triangulation_3<Domain, CGAL::Default, Tag>::type;
  using C3T3 = CGAL::Mesh_complex_3_in_triangulation_3<Tr>;
  using Criteria = CGAL::Mesh_criteria_3<Tr, CGAL::Mesh_edge_criteria_3<Tr>, Mesh_3_facet_criteria<Tr>,
                                         CGAL::Mesh_cell_criteria_3<Tr>>;
};

/// `Labeled_mesh_domain_3::create_implicit_mesh_domain(f, bbox, relative_error_bound)`.
/// The error bound of Mesh_3 is relative to half the diagonal of the bounding box.
template <class Domain, class Function, class BoundingObject, class Segments>
Domain make_implicit_mesh_domain(const Function& f, const BoundingObject& bounds, double relative_error, Segments seeds)
{
  namespace p = CGAL::parameters;
  using Base = typename Domain::Base;
#if CGAL_NLPSS_MESH_3_NAMED_PARAMETERS
  return Domain(Base::create_implicit_mesh_domain(f, bounds, p::relative_error_bound(relative_error)), f, std::move(seeds));
#else
  return Domain(Base::create_implicit_mesh_domain(f, bounds, p::relative_error_bound = relative_error), f, std::move(seeds));
#endif
}

/// Surface-only criteria (no cell criteria); no facet whose surface Delaunay ball is smaller
/// than `min_radius` is refined.
template <class Criteria>
Criteria make_facet_criteria(double angle, double size, double distance, double min_radius)
{
  return Criteria(typename Criteria::Facet_criteria(angle, size, distance, min_radius),
                  typename Criteria::Cell_criteria(0, 0));
}

/*
  make_mesh_3 without perturbation, exudation or optimisation (a surface mesh is all we want),
  with the requested topology and, where the CGAL version allows it, a stop flag checked
  between refinement steps. Returns the complex.
*/
template <class C3T3, class Domain, class Criteria>
C3T3 make_surface_mesh_3(const Domain& domain, const Criteria& criteria, Mesh_topology topology,
                         std::atomic<bool>* stop)
{
  namespace p = CGAL::parameters;
#if CGAL_NLPSS_MESH_3_NAMED_PARAMETERS
  (void)stop;
  switch (topology) {
  case Mesh_topology::manifold:
    return CGAL::make_mesh_3<C3T3>(domain, criteria, p::no_perturb().no_exude().manifold());
  case Mesh_topology::manifold_with_boundary:
    return CGAL::make_mesh_3<C3T3>(domain, criteria, p::no_perturb().no_exude().manifold_with_boundary());
  default:
    return CGAL::make_mesh_3<C3T3>(domain, criteria, p::no_perturb().no_exude().non_manifold());
  }
#else
  p::internal::Mesh_3_options options;
#  if CGAL_NLPSS_MESH_3_HAS_STOP_FLAG
  options.pointer_to_stop_atomic_boolean = stop;
#  else
  (void)stop;
#  endif
  switch (topology) {
  case Mesh_topology::manifold:
    return CGAL::make_mesh_3<C3T3>(domain, criteria, p::no_perturb(), p::no_exude(), p::manifold(), options);
  case Mesh_topology::manifold_with_boundary:
    return CGAL::make_mesh_3<C3T3>(domain, criteria, p::no_perturb(), p::no_exude(), p::manifold_with_boundary(), options);
  default:
    return CGAL::make_mesh_3<C3T3>(domain, criteria, p::no_perturb(), p::no_exude(), p::non_manifold(), options);
  }
#endif
}

template <class C3T3, class TriangleMesh>
void mesh_3_output(const C3T3& c3t3, TriangleMesh& mesh)
{
  CGAL::facets_in_complex_3_to_triangle_mesh(c3t3, mesh);
}

} // namespace internal
} // namespace NLPSS

// Before it reports some refinement errors ("is already inserted on surface"), Mesh_3 writes
// its complex to dump-bug.* in the working directory, and with this domain (CGAL 5.5) the
// dump itself crashes (a segmentation fault in output_to_medit, measured on 50 000 noisy
// samples of the fandisk). No file is written: the error reaches the reconstruction, which
// reports it.
// The dump is also the one hook that runs in the failing thread just before the error is
// thrown, and in parallel Mesh_3 that thread still holds the locks of the conflict zone it was
// refining. The exception leaves them locked; a thread of higher lock priority that needs one
// of those cells spins on it for ever (Spatial_lock_grid_3's priority-blocking lock checks no
// stop flag), TBB's wait for the running tasks never returns, and the reconstruction hangs
// instead of reporting the error (a CI run of the fandisk test in test_reconstruction.cpp timed out at 600 s, its
// 180 s cancellation unheard). Releasing the failing thread's locks here lets the other tasks
// finish and the error reach the caller.
namespace NLPSS {
namespace internal {
template <class C3t3>
void release_this_threads_mesh_3_locks(const C3t3& c3t3)
{
  c3t3.triangulation().unlock_all_elements();
}
} // namespace internal
} // namespace NLPSS
template <>
struct Dump_c3t3<NLPSS::internal::Mesh_3_types<Epick, Parallel_if_available_tag>::C3T3, true>
{
  template <class C3t3> void dump_c3t3(const C3t3& c3t3, const std::string&) const { NLPSS::internal::release_this_threads_mesh_3_locks(c3t3); }
};
template <>
struct Dump_c3t3<NLPSS::internal::Mesh_3_types<Epick, Parallel_if_available_tag>::C3T3, false>
{
  template <class C3t3> void dump_c3t3(const C3t3& c3t3, const std::string&) const { NLPSS::internal::release_this_threads_mesh_3_locks(c3t3); }
};
} // namespace CGAL

#endif // CGAL_NLPSS_INTERNAL_MESHER_COMPATIBILITY_H
