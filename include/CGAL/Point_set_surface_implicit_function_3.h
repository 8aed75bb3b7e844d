// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_POINT_SET_SURFACE_IMPLICIT_FUNCTION_3_H
#define CGAL_POINT_SET_SURFACE_IMPLICIT_FUNCTION_3_H

#include <CGAL/PSS_sample_set_3.h>
#include <CGAL/NLPSS/exceptions.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <type_traits>
#include <utility>
#include <vector>

namespace CGAL {

namespace NLPSS {
namespace internal {

// The reference scale of a surface: t0() for the non-local surface, scale() for a local model.
template <class S, class = void>
struct Has_t0 : std::false_type {};
template <class S>
struct Has_t0<S, decltype(void(std::declval<const S&>().t0()))> : std::true_type {};

template <class S>
double reference_scale(const S& s)
{
  if constexpr (Has_t0<S>::value) return s.t0();
  else return s.scale();
}

inline double smoothstep(double u)
{
  if (u <= 0) return 0;
  if (u >= 1) return 1;
  return u * u * (3 - 2 * u);
}

} // namespace internal
} // namespace NLPSS

/*!
\ingroup PkgNLPSSRef

\brief Adapts any point set surface of this package (the five local models and
`Non_local_point_set_surface_3`) to CGAL's `ImplicitFunction` concept, with the interface of
`Poisson_reconstruction_function` (`operator()`, `bounding_sphere()`, `get_inner_point()`),
so that code written for Poisson works by swapping the type.

<b>The function.</b> Let `t0` be the reference scale of the surface (`t0()` of the non-local
surface, `scale()` of a local model), `c = data_radius_factor()` (2 by default) and `d(x)` the
distance from `x` to the nearest <em>cell representative</em>: the mean of the samples in a
cube of side `t0 / 2` whose normals point to the same side, with their mean normal
(`PSS_sample_set_3::cell_representatives()`). `d(x)` is within the cube's diagonal (0.87 `t0`)
of the distance to the nearest sample, and searching the representatives from far away is
cheap (inside a shape every sample is about as far). Then
- for `d(x) <= c t0`: `f(x)` is the surface's own implicit function, `surface.evaluate(x).value`
  (for NLPSS the f_NL of eq. (11));
- for `d(x) >= (c + 1) t0`: `f(x)` is the <em>far field</em> `g(x) = (1 - 2 w(x)) d(x)`, with
  `w` the generalized winding number of the oriented cell representatives (Barill et al.,
  "Fast winding numbers for soups and clouds", 2018): `w(x) = sum a_i <p_i - x, n_i> / (4 pi |p_i - x|^3)`,
  `a_i` the area the representative stands for (its number of samples times 1.2 s^2, `s` the
  average spacing). `w` is about 1 inside a closed surface and 0 outside, and smooth (harmonic)
  away from the data, so `g` is about `-d` inside and `+d` outside;
- in between, `f = (1 - l) f_surface + l g` with `l = smoothstep((d - c t0) / t0)`;
- finally `f` is replaced by `max(f, d(x) - D)`, `D = diag / 2 + (c + 1) t0` the
  <em>closing distance</em> (`diag` the samples' bounding box diagonal). No point inside a
  closed surface is that far from the samples, so this changes no sign there; for an open
  surface it closes the far-field continuation of the border at distance `D` from the data,
  so that the zero set never reaches `bounding_sphere()` (where Surface_mesher may refine
  forever and Mesh_3 cuts the surface open).

Far from a closed surface `f` has no zero crossing ("ghost" components), is positive outside
the data and negative inside, so both meshers' seed searches terminate, and the expensive
surface evaluation is skipped where it is not used. The far field was first the signed distance
to the tangent planes of the 8 nearest representatives: outside the fandisk (50 000 noisy
samples) it changed sign on sheets 0.57-1.0 away from the data (diagonal 1.45), which the
meshers refined before the open-surface rule removed them (Surface_mesher: 36 M calls, 66 s)
and on which parallel Mesh_3 always failed; with the winding number both mesh it in 11.8-13.1 s
(4.5-5.2 M calls). Beside an <em>open</em> surface `w` stays between -1/2 and 1/2, so `g` is
positive on both sides and the zero set closes behind the border within `(c + 1) t0` of the
data; the reconstruction functions remove the faces far from the samples (see
`nlpss_surface_reconstruction_delaunay()`). One evaluation of `g` sums over every
representative (cubes of `t0 / 2`: about a thousand at 50 000 samples); the meshers call it
only far from the data.

<b>Copies and threads.</b> All state (a copy of the surface, itself a shared pointer, the
inner point and an evaluation counter) is held by a `std::shared_ptr`: copies are cheap and
share it, as the meshers require. `operator()` and every const member function are thread
safe (the counter is atomic), as parallel Mesh_3 requires.

\cgalModels `ImplicitFunction`

\tparam Surface `Non_local_point_set_surface_3` or a model of `LocalPointSetSurface_3`
(`APSS_surface_3`, ...): a type with `Geom_traits`, `evaluate(const NLPSS::Vector3&)`,
`samples()` and `t0()` or `scale()`.
*/
template <class Surface>
class Point_set_surface_implicit_function_3
{
public:
  /// The wrapped surface type.
  using Surface_type = Surface;
  /// The kernel of the surface.
  using Geom_traits = typename Surface::Geom_traits;
  /// Number type of the function values.
  using FT = typename Geom_traits::FT;
  /// Point type (as in `Poisson_reconstruction_function`).
  using Point = typename Geom_traits::Point_3;
  /// Same as `Point`.
  using Point_3 = Point;
  /// Vector type.
  using Vector = typename Geom_traits::Vector_3;
  /// Sphere type of `bounding_sphere()`.
  using Sphere = typename Geom_traits::Sphere_3;
  /// Double precision vector of the computations (`Eigen::Vector3d`).
  using Vector3 = NLPSS::Vector3;

  /// Where a point lies with respect to the data (see the class documentation).
  enum Region { NEAR_DATA = 0, BLEND = 1, FAR_FIELD = 2 };

  /*!
  Wraps `surface` (copied; the copy shares the samples). Computes the inner point eagerly
  (a few hundred evaluations of the surface).
  \param surface the surface whose zero set is meshed.
  \param data_radius_factor `c`: the surface's own function is used up to `c t0` from the
  nearest sample; must be positive.
  \throws NLPSS::Invalid_parameter if `c` is not positive.
  */
  explicit Point_set_surface_implicit_function_3(const Surface& surface, double data_radius_factor = 2.0)
    : m(std::make_shared<State>(surface, data_radius_factor))
  {
    m->compute_inner_point();
  }

  // ---- ImplicitFunction -------------------------------------------------------------
  /// f(p): negative inside, positive outside, zero on the surface.
  FT operator()(const Point& p) const { return FT(value(to_vector3(p))); }

  /// f(x) on Eigen vectors.
  double value(const Vector3& x) const
  {
    m->evaluations.fetch_add(1, std::memory_order_relaxed);
    return m->value(x);
  }

  /// Gradient of f by central differences (step `1e-3 t0`).
  Vector gradient(const Point& p) const
  {
    const Vector3 g = gradient(to_vector3(p));
    return Vector(g.x(), g.y(), g.z());
  }
  /// Gradient of f at x (Eigen vectors).
  Vector3 gradient(const Vector3& x) const
  {
    const double h = 1e-3 * m->t0;
    Vector3 g;
    for (int a = 0; a < 3; ++a) {
      Vector3 xp = x, xm = x;
      xp[a] += h;
      xm[a] -= h;
      g[a] = (value(xp) - value(xm)) / (2 * h);
    }
    return g;
  }

  /// The unit outward normal at p: the normalised gradient (the surface's primitive normal,
  /// or the nearest sample's normal, where the gradient vanishes).
  Vector normal(const Point& p) const
  {
    const Vector3 n = unit_normal(to_vector3(p));
    return Vector(n.x(), n.y(), n.z());
  }
  /// The unit outward normal at x (Eigen vectors), as `normal()`.
  Vector3 unit_normal(const Vector3& x) const
  {
    if (!x.allFinite()) return Vector3::Constant(std::numeric_limits<double>::quiet_NaN());
    const Vector3 g = gradient(x);
    const double len = g.norm();
    if (len > 1e-12 && std::isfinite(len)) return g / len;
    if (m->region(x) != FAR_FIELD) {
      const Vector3 n = m->surface.evaluate(x).normal;
      if (n.allFinite() && n.norm() > 0) return n.normalized();
    }
    return m->samples().normal(m->samples().nearest(x).first);
  }

  /*!
  A sphere strictly enclosing the zero set and the region f < 0: centred at the centre of the
  samples' bounding box, of radius `diag / 2 + D + t0 = diag + (c + 2) t0` (`D` the closing
  distance). For Poisson it is the bounding sphere of its triangulation.
  */
  Sphere bounding_sphere() const
  {
    return Sphere(to_point(bounding_sphere_center()), FT(bounding_sphere_squared_radius()));
  }
  /// The centre of `bounding_sphere()` in double precision, whatever the kernel's `FT` (the
  /// reconstruction functions take it, so that float data does not round the meshers' domain).
  Vector3 bounding_sphere_center() const { return 0.5 * (m->samples().bbox_min() + m->samples().bbox_max()); }
  /// The squared radius of `bounding_sphere()` in double precision.
  double bounding_sphere_squared_radius() const
  {
    const double r = 0.5 * m->samples().bbox_diagonal() + closing_distance() + m->t0;
    return r * r;
  }

  /*!
  A point where f < 0, as deep as was found: the minimum of f over the candidates
  p_i - delta n_i (about 64 samples spread over the input, delta = 1, 2, 4, ..., 64 spacings,
  up to the bounding radius). For Poisson it is the "sink", the minimum of f.
  \throws NLPSS::Invalid_point_set if no candidate has f < 0 (no inside: inconsistently
  oriented normals).
  */
  Point get_inner_point() const { return to_point(m->inner); }
  /// `get_inner_point()` in double precision.
  const Vector3& inner_point() const { return m->inner; }
  /// f at `get_inner_point()` (negative).
  double inner_value() const { return m->inner_value; }

  // ---- access -------------------------------------------------------------------------
  /// The wrapped surface (the function's copy).
  const Surface& surface() const { return m->surface; }
  /// The samples of the surface.
  const PSS_sample_set_3& samples() const { return m->samples(); }
  /// The reference scale t0.
  double t0() const { return m->t0; }
  /// `c`: see the class documentation.
  double data_radius_factor() const { return m->c; }
  /// `D = diag / 2 + (c + 1) t0`: f >= d(x) - D (see the class documentation).
  double closing_distance() const { return m->closing; }
  /// Distance from x to the nearest sample.
  double distance_to_data(const Vector3& x) const { return std::sqrt(m->samples().nearest(x).second); }
  /// Distance from p to the nearest sample.
  double distance_to_data(const Point& p) const { return distance_to_data(to_vector3(p)); }
  /// Which of the three definitions of f applies at p.
  Region region(const Point& p) const { return m->region(to_vector3(p)); }
  /// The far field g(x) alone.
  double far_field(const Vector3& x) const { return m->far_field(x); }
  /// Number of calls of `operator()` / `value()` so far, over all copies and threads.
  std::size_t number_of_evaluations() const { return m->evaluations.load(std::memory_order_relaxed); }
  /// Sets the count of `number_of_evaluations()` to 0.
  void reset_number_of_evaluations() const { m->evaluations.store(0, std::memory_order_relaxed); }

  /// Conversion of a point to double precision.
  static Vector3 to_vector3(const Point& p) { return NLPSS::to_vector3(p); }
  /// Conversion of a double precision vector to a point.
  static Point to_point(const Vector3& v) { return Point(FT(v.x()), FT(v.y()), FT(v.z())); }

private:
  struct State
  {
    Surface surface;
    double t0 = 0, c = 2, closing = 0;
    Vector3 inner = Vector3::Zero();
    double inner_value = 0;
    mutable std::atomic<std::size_t> evaluations{0};
    static constexpr std::size_t min_cells = 8;

    // The cell representatives that d(x) and g(x) are computed over (or the samples).
    std::shared_ptr<const PSS_sample_set_3> cells;

    State(const Surface& s, double cf) : surface(s), t0(NLPSS::internal::reference_scale(s)), c(cf)
    {
      if (!(cf > 0) || !std::isfinite(cf)) throw NLPSS::Invalid_parameter("data_radius_factor must be positive");
      if (!(t0 > 0)) throw NLPSS::Invalid_parameter("the surface's reference scale must be positive");
      closing = 0.5 * samples().bbox_diagonal() + (c + 1) * t0;
      cells = PSS_sample_set_3::cell_representatives_if_usable(samples(), cell_per_t0 * t0, min_cells);
    }
    // Cubes of t0 / 2: d(x) within 0.87 t0 of the distance to the samples, and a search from
    // far away (the meshers evaluate f inside the shape, where every sample is about as far)
    // visits a few thousand representatives instead of every sample: with the samples, the
    // searches were three quarters of the meshing time of the interpolated NLPSS at 50k.
    static constexpr double cell_per_t0 = 0.5;

    const PSS_sample_set_3& samples() const { return surface.samples(); }
    const PSS_sample_set_3& data() const { return cells ? *cells : samples(); }

    Region region(const Vector3& x) const
    {
      const double d = std::sqrt(data().nearest(x).second);
      return d <= c * t0 ? NEAR_DATA : (d >= (c + 1) * t0 ? FAR_FIELD : BLEND);
    }

    double far_field(const Vector3& x) const { return far_field(x, std::sqrt(data().nearest(x).second)); }
    // d: the distance from x to the nearest representative (value() has it already).
    double far_field(const Vector3& x, double d) const
    {
      // Each representative stands for mass x (area per sample) of the surface; about 1.2 s^2
      // per sample (measured on the benchmark's shapes, see nlpss_surface_reconstruction_delaunay.h).
      // Inside a closed surface w is about 1 and stays above 1/2 unless the areas are
      // underestimated by half.
      if (!std::isfinite(d)) return x.allFinite() ? std::numeric_limits<double>::infinity() : std::numeric_limits<double>::quiet_NaN();
      const PSS_sample_set_3& D = data();
      const double s = samples().average_spacing();
      const double area_per_mass = 1.2 * s * s / (4 * 3.14159265358979323846);
      double w = 0;
      for (std::size_t j = 0; j < D.size(); ++j) {
        const Vector3 r = D.point(j) - x;
        const double r2 = r.squaredNorm();
        if (r2 > 0) w += D.mass(j) * r.dot(D.normal(j)) / (r2 * std::sqrt(r2));
      }
      w *= area_per_mass;
      return (1 - 2 * w) * d;
    }

    double value(const Vector3& x) const
    {
      if (!x.allFinite()) return std::numeric_limits<double>::quiet_NaN();
      const double d = std::sqrt(data().nearest(x).second);
      const double l = NLPSS::internal::smoothstep((d - c * t0) / t0);
      double f = 0;
      if (l < 1) {
        const double fs = surface.evaluate(x).value;
        f = fs;
        if (!std::isfinite(fs) || l > 0) {
          const double g = far_field(x, d);
          if (!std::isfinite(fs)) f = g;
          if (l > 0) f = (1 - l) * f + l * g;
        }
      } else {
        f = far_field(x, d);
      }
      return (std::max)(f, d - closing);
    }

    void compute_inner_point()
    {
      const PSS_sample_set_3& S = samples();
      const double s = S.average_spacing();
      const double rmax = S.bbox_diagonal();
      const std::size_t n = S.size();
      const std::size_t count = (std::min<std::size_t>)(64, n);
      double best = std::numeric_limits<double>::infinity();
      Vector3 arg = S.centroid();
      // The centroid first (the deepest point of many closed shapes).
      {
        const double f = value(arg);
        if (f < best) best = f;
      }
      for (std::size_t k = 0; k < count; ++k) {
        const std::size_t i = (k * n) / count;
        for (double delta = s; delta <= 64 * s && delta <= rmax; delta *= 2) {
          const Vector3 x = S.point(i) - delta * S.normal(i);
          const double f = value(x);
          if (f < best) { best = f; arg = x; }
        }
      }
      if (!(best < 0))
        throw NLPSS::Invalid_point_set("no point with f < 0 found: are the normals consistently oriented?");
      inner = arg;
      inner_value = best;
    }
  };

  std::shared_ptr<State> m;
};

/// Makes the implicit function of `surface` (see `Point_set_surface_implicit_function_3`).
template <class Surface>
Point_set_surface_implicit_function_3<Surface>
make_point_set_surface_implicit_function_3(const Surface& surface, double data_radius_factor = 2.0)
{
  return Point_set_surface_implicit_function_3<Surface>(surface, data_radius_factor);
}

} // namespace CGAL

#endif // CGAL_POINT_SET_SURFACE_IMPLICIT_FUNCTION_3_H
