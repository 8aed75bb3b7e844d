// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_NLPSS_INTERNAL_LOCAL_PSS_BASE_H
#define CGAL_NLPSS_INTERNAL_LOCAL_PSS_BASE_H

#include <CGAL/PSS_sample_set_3.h>
#include <CGAL/NLPSS/Length.h>
#include <CGAL/NLPSS/internal/Algebraic_sphere.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

namespace CGAL {
namespace NLPSS {

/// \ingroup PkgNLPSSRef
/// Bits of `PSS_evaluation::flags` and `PSS_projection::flags`: what the model had to do.
enum PSS_flag : unsigned {
  /// Fewer than `support_neighbors` samples were within the scale t: the support was grown
  /// to 1.5 times the distance to the k-th nearest sample (continuous in x).
  SUPPORT_GROWN = 1u,
  /// The neighbourhood was degenerate for the model's primitive (e.g. a sphere fit on
  /// coincident samples); a plane through the weighted centroid was used instead.
  PLANE_FALLBACK = 2u,
  /// The projection did not converge within the iteration limit; the last iterate is returned.
  NOT_CONVERGED = 4u
};

/// \ingroup PkgNLPSSRef
/// Value of the implicit function f(x) (signed distance to the primitive fitted at x,
/// negative inside) and the unit primitive normal at x.
struct PSS_evaluation
{
  /// f(x).
  double value = 0;
  /// The unit normal of the primitive at x.
  Vector3 normal = Vector3::UnitZ();
  /// `PSS_flag` bits.
  unsigned flags = 0;
};

/// \ingroup PkgNLPSSRef
/// Result of the projection of a point onto a point set surface.
struct PSS_projection
{
  /// The projected point.
  Vector3 point = Vector3::Zero();
  /// The unit surface normal there.
  Vector3 normal = Vector3::UnitZ();
  /// The number of iterations made.
  int iterations = 0;
  /// `PSS_flag` bits, of all iterations.
  unsigned flags = 0;
  /// Whether the projection converged (`NOT_CONVERGED` is not set).
  bool converged() const { return (flags & NOT_CONVERGED) == 0; }
};

namespace internal {

// Compactly supported weight of MeshLab's APSS/RIMLS: (1 - d^2/r^2)^4, C^3 at the border.
inline double pss_weight(double d2_over_r2)
{
  if (d2_over_r2 >= 1) return 0;
  const double a = 1 - d2_over_r2;
  const double a2 = a * a;
  return a2 * a2;
}

// A weighted neighbourhood in the local frame of a query point q: y_i = (p_i - q) / r, and
// the normals the fit uses (the samples', unless a Fit_context says otherwise).
struct Neighborhood
{
  std::vector<std::uint32_t> index;
  std::vector<Vector3> y;       // local positions
  std::vector<double> d2;       // |y_i|^2
  std::vector<Vector3> n;       // unit normals
  std::vector<double> m;        // masses (1 but for cell representatives): kernel weight factors
  double radius = 0;
  unsigned flags = 0;
};

// What the fits over the sample set `set` by the calling thread see, set for a scope by a
// Fit_context guard: by default every sample with its own normal. Leave-one-out and
// cross-validation change it: one sample can be left out (its descriptor must not contain its
// own noise), and the normals can be replaced by another array, itself with a few per-sample
// overrides (normals estimated without the left-out sample, see Scale_selection.h), and the
// neighbours can come from a candidate pool. Every sample set has its own view (see
// Fit_context).
// A pool of candidate neighbours: every sample of the set within `radius` of `center`. A fit
// at q whose support ball lies inside the pool's ball selects its neighbours from the pool
// instead of searching the kd-tree (the same samples); the fits of one patch descriptor share
// one pool (one search per patch instead of one per grid point).
struct Neighbor_pool
{
  Vector3 center = Vector3::Zero();
  double radius = 0;
  std::vector<std::uint32_t> index;
  std::vector<double> x, y, z;     // their positions, contiguous: the scans vectorise
  std::vector<double> nx, ny, nz;  // their normals and masses: a fit over the pool reads the
  std::vector<double> mass;        // pool, not the whole set at random (cache misses at 413k)
  // The samples of `set` within `r` of `c`; `found` gets them with their squared distances.
  void fill(const PSS_sample_set_3& set, const Vector3& c, double r, std::vector<Neighbor>& found)
  {
    center = c;
    radius = r;
    set.radius_search(c, r, found);
    const std::size_t n = found.size();
    index.resize(n); x.resize(n); y.resize(n); z.resize(n); nx.resize(n); ny.resize(n); nz.resize(n); mass.resize(n);
    for (std::size_t a = 0; a < n; ++a) {
      const std::uint32_t j = found[a].first;
      index[a] = j;
      const Vector3& p = set.point(j);
      x[a] = p.x(); y[a] = p.y(); z[a] = p.z();
      const Vector3& v = set.normal(j);
      nx[a] = v.x(); ny[a] = v.y(); nz[a] = v.z();
      mass[a] = set.mass(j);
    }
  }
  // The pool's samples strictly closer than r to c, in the pool's order, by their sample
  // indices (local: by their positions in the pool).
  void within(const Vector3& c, double r, std::vector<Neighbor>& out, bool local = false) const
  {
    const std::size_t n = index.size();
    thread_local std::vector<double> d2;
    d2.resize(n);
    const double cx = c.x(), cy = c.y(), cz = c.z(), r2 = r * r;
    for (std::size_t a = 0; a < n; ++a) {
      const double dx = x[a] - cx, dy = y[a] - cy, dz = z[a] - cz;
      d2[a] = dx * dx + dy * dy + dz * dz;
    }
    out.resize(n);
    std::size_t k = 0;
    for (std::size_t a = 0; a < n; ++a) {  // branch-free compaction
      out[k] = Neighbor(local ? std::uint32_t(a) : index[a], d2[a]);
      k += d2[a] < r2;
    }
    out.resize(k);
  }
  // Whether a search of radius r around c lies inside the pool's ball.
  bool holds(const Vector3& c, double r) const { return r <= radius - (c - center).norm(); }
};

struct Fit_view
{
  const PSS_sample_set_3* set = nullptr;
  std::uint32_t left_out = std::uint32_t(-1);
  const std::vector<Vector3>* normals = nullptr;
  const std::vector<std::pair<std::uint32_t, Vector3>>* normal_overrides = nullptr;
  const Neighbor_pool* pool = nullptr;
};

// The calling thread's views, one per sample set whose fits it changes (a sample left out of
// the input set while the coarse and fine fits over their cell representatives search their
// own candidate pools): three slots, free ones with a null set.
inline std::array<Fit_view, 3>& current_fit_views()
{
  thread_local std::array<Fit_view, 3> views;
  return views;
}

// What the calling thread's fits over `set` see (the default view if none was set).
inline const Fit_view& fit_view_of(const PSS_sample_set_3& set)
{
  static const Fit_view none;
  for (const Fit_view& v : current_fit_views())
    if (v.set == &set) return v;
  return none;
}

// The samples of `set` strictly closer than r to c, from the thread's candidate pool where its
// ball holds the query's (the kd-tree's answer, in the pool's order), else from the kd-tree.
inline void samples_within(const PSS_sample_set_3& set, const Vector3& c, double r, std::vector<Neighbor>& out)
{
  const Fit_view& view = fit_view_of(set);
  if (!(view.pool && view.pool->holds(c, r))) {
    set.radius_search(c, r, out);
    return;
  }
  view.pool->within(c, r, out);
}

// One cell representative of `set` replaced, for the fits of the calling thread, by the
// representative of its cell without one sample (position, normal and mass of the others;
// none if mass is 0): the leave-one-out of a sample from a fit over cell representatives.
struct Cell_downdate
{
  const PSS_sample_set_3* set = nullptr;
  std::uint32_t index = 0;
  Vector3 point = Vector3::Zero(), normal = Vector3::UnitZ();
  double mass = 0;
};

// The per-thread state of the fits (views, cell downdates) is a small array of slots, each for
// one sample set (`set`, null when free). The slot to write for `set`: its own, else a free
// one, else the last.
template <class Slot, std::size_t K>
Slot& slot_for(std::array<Slot, K>& slots, const PSS_sample_set_3* set)
{
  for (Slot& v : slots)
    if (v.set == set) return v;
  for (Slot& v : slots)
    if (v.set == nullptr) return v;
  return slots.back();
}

// The calling thread's cell downdates: one per set of cell representatives (S_t0's and
// S_t1's can both be over cells), each applied to the fits over its set only.
inline std::array<Cell_downdate, 2>& current_cell_downdates()
{
  thread_local std::array<Cell_downdate, 2> d;
  return d;
}

// Representative `cell` of `cells` (see PSS_sample_set_3::cell_representatives, its normals'
// sum `normal_sum`) without the member at p with normal n.
inline Cell_downdate cell_without(const PSS_sample_set_3& cells, std::uint32_t cell, const Vector3& normal_sum,
                                  const Vector3& p, const Vector3& n)
{
  Cell_downdate d;
  d.set = &cells;
  d.index = cell;
  const double m = cells.mass(cell);
  d.mass = m - 1;
  if (d.mass > 0) {
    d.point = (m * cells.point(cell) - p) / d.mass;
    const Vector3 s = normal_sum - n;
    d.normal = s.norm() > 1e-6 * d.mass ? Vector3(s.normalized()) : cells.normal(cell);
  }
  return d;
}

// Sets the calling thread's cell downdate of one set for a scope (see slot_for).
struct Cell_downdate_context
{
  std::array<Cell_downdate, 2> previous;
  explicit Cell_downdate_context(const Cell_downdate& d) : previous(current_cell_downdates())
  {
    slot_for(current_cell_downdates(), d.set) = d;
  }
  ~Cell_downdate_context() { current_cell_downdates() = previous; }
  Cell_downdate_context(const Cell_downdate_context&) = delete;
  Cell_downdate_context& operator=(const Cell_downdate_context&) = delete;
};

// Sets the calling thread's view of one sample set for a scope (see slot_for). One view per
// set: while a sample is left out of the input set, the coarse fits over cell representatives
// keep their candidate pool (with a single view they lost it, and the coarse fit at every
// patch's base point searched the kd-tree: at 413k samples the patches' kd-tree searches
// 4.3 -> 1.7 % of the profile; the construction's time did not change measurably).
struct Fit_context
{
  std::array<Fit_view, 3> previous;
  explicit Fit_context(const Fit_view& v) : previous(current_fit_views()) { slot_for(current_fit_views(), v.set) = v; }
  // Leave-one-out of sample i of `set` (none for std::size_t(-1)), the samples' normals, the
  // current candidate pool kept.
  Fit_context(const PSS_sample_set_3& set, std::size_t i) : previous(current_fit_views())
  {
    Fit_view v;
    v.set = &set;
    v.left_out = std::uint32_t(i);
    v.pool = fit_view_of(set).pool;
    slot_for(current_fit_views(), &set) = v;
  }
  // The current view of `set` (left-out sample, normals) with the candidate pool `pool`.
  Fit_context(const PSS_sample_set_3& set, const Neighbor_pool& pool) : previous(current_fit_views())
  {
    Fit_view v = fit_view_of(set);
    v.set = &set;
    v.pool = &pool;
    slot_for(current_fit_views(), &set) = v;
  }
  ~Fit_context() { current_fit_views() = previous; }
  Fit_context(const Fit_context&) = delete;
  Fit_context& operator=(const Fit_context&) = delete;
};

/*
  Shared implementation of the LocalPointSetSurface_3 concept (CRTP). A model provides
    Algebraic_sphere fit(const Vector3& q, const Neighborhood&, unsigned& flags) const;
  the base supplies the support rule, the implicit function, the projection loop and the
  kernel-typed interface. Every model is a shared pointer to the samples plus a scale:
  cheap to copy, const member functions are thread safe.
*/
template <class Derived, class GeomTraits>
class Local_PSS_base
{
public:
  using Geom_traits = GeomTraits;
  using FT = typename GeomTraits::FT;
  using Point_3 = typename GeomTraits::Point_3;
  using Vector_3 = typename GeomTraits::Vector_3;
  using Sample_set = PSS_sample_set_3;

  Local_PSS_base(std::shared_ptr<const PSS_sample_set_3> samples, Length scale)
    : m_samples(std::move(samples))
  {
    if (!m_samples) throw Invalid_parameter("null sample set");
    scale.check_positive("the scale t");
    m_t = scale.resolve(m_samples->average_spacing());
    m_tolerance = 1e-7 * m_t;
  }

  const std::shared_ptr<const PSS_sample_set_3>& sample_set() const { return m_samples; }
  const PSS_sample_set_3& samples() const { return *m_samples; }
  /// The scale t (absolute).
  double scale() const { return m_t; }
  /// Minimum number of samples in a support (default 8).
  std::size_t support_neighbors() const { return m_k; }
  void set_support_neighbors(std::size_t k) { if (k < 1) throw Invalid_parameter("support_neighbors must be >= 1"); m_k = k; }
  /// The same model at another scale, sharing the samples.
  Derived at_scale(Length t) const { Derived d(static_cast<const Derived&>(*this)); d.reset_scale(t); return d; }
  /// The same model over other samples (e.g. cell representatives), at the absolute scale t.
  Derived over(std::shared_ptr<const PSS_sample_set_3> samples, double t) const
  {
    if (!samples) throw Invalid_parameter("null sample set");
    Derived d(static_cast<const Derived&>(*this));
    static_cast<Local_PSS_base&>(d).m_samples = std::move(samples);
    d.reset_scale(Length::absolute(t));
    return d;
  }

  void set_projection_tolerance(double tol) { m_tolerance = tol; }
  void set_max_iterations(int it) { m_max_iterations = it; }
  int max_iterations() const { return m_max_iterations; }

  /// `Leave_out guard(samples, i)` leaves sample `i` of `samples` out of every fit of the
  /// calling thread over them for the guard's lifetime.
  using Leave_out = Fit_context;

  // ---- support rule --------------------------------------------------------------
  // r(x) = max(t, 1.5 d_k(x)), d_k the distance to the k-th nearest sample: continuous in x,
  // never fewer than k neighbours, flagged SUPPORT_GROWN when r > t. What the fit sees is
  // the thread's Fit_view.
  void gather(const Vector3& q, Neighborhood& nb) const
  {
    thread_local std::vector<Neighbor> found;
    thread_local std::vector<double> dist;
    const PSS_sample_set_3& S = *m_samples;
    const Fit_view& view = fit_view_of(S);
    double r = m_t;
    nb.flags = 0;
    // From the thread's candidate pool where its ball holds the search (`found` then holds
    // positions in the pool), else from the kd-tree.
    const Neighbor_pool* pool = nullptr;
    auto search = [&](double radius) {
      pool = view.pool && view.pool->holds(q, radius) ? view.pool : nullptr;
      if (pool) pool->within(q, radius, found, true);
      else S.radius_search(q, radius, found);
    };
    search(r);
    // The support grows only if fewer than k samples lie within t / 1.5: counting them is
    // enough (the coarse fits have hundreds of neighbours, selecting the k-th costs more).
    const double no_growth2 = r * r / 2.25;
    std::size_t close = 0;
    for (const auto& a : found) close += a.second <= no_growth2;
    if (close < m_k) {
      double dk2 = 0;
      if (found.size() >= m_k) {
        dist.resize(found.size());
        for (std::size_t i = 0; i < found.size(); ++i) dist[i] = found[i].second;
        std::nth_element(dist.begin(), dist.begin() + (m_k - 1), dist.end());
        dk2 = dist[m_k - 1];
      } else {
        S.k_nearest(q, m_k, found);
        pool = nullptr;
        // None where the squared distances overflow: an infinite, empty support.
        dk2 = found.empty() ? std::numeric_limits<double>::infinity() : found.back().second;
      }
      const double grown = 1.5 * std::sqrt(dk2);
      if (grown > r) {
        r = grown;
        nb.flags |= SUPPORT_GROWN;
        search(r);
      }
    }
    nb.radius = r;
    const double inv_r = 1 / r;
    const std::vector<Vector3>& normals = view.normals ? *view.normals : S.normals();
    nb.index.resize(found.size());
    nb.y.resize(found.size());
    nb.d2.resize(found.size());
    nb.n.resize(found.size());
    nb.m.resize(found.size());
    const std::array<Cell_downdate, 2>& downdates = current_cell_downdates();
    const Cell_downdate& down = downdates[0].set == &S ? downdates[0] : downdates[1];
    const std::uint32_t replaced = down.set == &S ? down.index : std::uint32_t(-1);
    const std::uint32_t skip = view.left_out;
    std::size_t k = 0;
    // One pass for both sources: the sample j of found[i] (by its position in the pool, or
    // itself), without the left-out sample, with the cell downdate.
    auto copy = [&](auto from_pool) {
      constexpr bool P = decltype(from_pool)::value;
      // Locals, not the thread-local vectors' members: the stores into nb would otherwise
      // reload them, and re-reading y_i for |y_i|^2 stalled on the store just made.
      const Neighbor* f = found.data();
      const std::size_t count = found.size();
      std::uint32_t* out_index = nb.index.data();
      Vector3* out_y = nb.y.data();
      double* out_d2 = nb.d2.data();
      Vector3* out_n = nb.n.data();
      double* out_m = nb.m.data();
      for (std::size_t i = 0; i < count; ++i) {
        const std::uint32_t a = f[i].first;
        const std::uint32_t j = P ? pool->index[a] : a;
        if (j == skip) continue;
        out_index[k] = j;
        if (j == replaced) {
          // The cell without the left-out sample: dropped if empty or out of the support.
          const Vector3 y = (down.point - q) * inv_r;
          out_y[k] = y;
          out_d2[k] = y.squaredNorm();
          out_n[k] = down.normal;
          out_m[k] = down.mass;
          k += down.mass > 0 && out_d2[k] < 1;
          continue;
        }
        Vector3 y;
        if (P) {
          y = (Vector3(pool->x[a], pool->y[a], pool->z[a]) - q) * inv_r;
          out_n[k] = view.normals ? normals[j] : Vector3(pool->nx[a], pool->ny[a], pool->nz[a]);
          out_m[k] = pool->mass[a];
        } else {
          y = (S.point(j) - q) * inv_r;
          out_n[k] = normals[j];
          out_m[k] = S.mass(j);
        }
        out_y[k] = y;
        out_d2[k] = y.squaredNorm();
        ++k;
      }
    };
    if (pool) copy(std::true_type());
    else copy(std::false_type());
    nb.index.resize(k); nb.y.resize(k); nb.d2.resize(k); nb.n.resize(k); nb.m.resize(k);
    if (view.normal_overrides)
      for (const auto& o : *view.normal_overrides)
        for (std::size_t i = 0; i < k; ++i)
          if (nb.index[i] == o.first) nb.n[i] = o.second;
  }

  // The primitive fitted at q, with its flags. At a non-finite q, or with no sample in the
  // support, the undefined primitive (NaN distance and normal), flagged NOT_CONVERGED.
  Algebraic_sphere primitive(const Vector3& q, unsigned& flags) const
  {
    thread_local Neighborhood nb;
    if (!q.allFinite()) { flags = NOT_CONVERGED; return Algebraic_sphere::undefined(); }
    gather(q, nb);
    flags = nb.flags;
    if (nb.y.empty()) { flags |= NOT_CONVERGED; return Algebraic_sphere::undefined(); }
    return derived().fit(q, nb, flags);
  }

  // ---- the point set surface -------------------------------------------------------
  /// f(x): signed distance from x to the primitive fitted at x (negative inside). NaN, flagged
  /// `NOT_CONVERGED`, where it is not defined: at a NaN or infinite x, or where the squared
  /// distances to the samples overflow.
  PSS_evaluation evaluate(const Vector3& x) const
  {
    PSS_evaluation e;
    const Algebraic_sphere s = primitive(x, e.flags);
    e.value = s.distance(x);
    e.normal = s.normal(x);
    if (!std::isfinite(e.value)) {
      e.value = std::numeric_limits<double>::quiet_NaN();
      e.flags |= NOT_CONVERGED;
    }
    return e;
  }

  /// Gradient of f by central differences (step 1e-4 t); the primitive normal of
  /// `evaluate()` is its first-order approximation and is what the algorithms use.
  Vector3 gradient(const Vector3& x) const
  {
    const double h = 1e-4 * m_t;
    Vector3 g;
    for (int a = 0; a < 3; ++a) {
      Vector3 xp = x, xm = x;
      xp[a] += h; xm[a] -= h;
      g[a] = (evaluate(xp).value - evaluate(xm).value) / (2 * h);
    }
    return g;
  }

  /// Projection of x onto the surface: the almost-orthogonal MLS projection (x is
  /// projected onto the primitive fitted at the current iterate until the iterate moves
  /// less than the tolerance, default 1e-7 t; at most 30 iterations). The iterations start at
  /// x, or at `*start` if given (a point close to the surface near x: fewer iterations).
  PSS_projection project(const Vector3& x, const Vector3* start = nullptr) const
  {
    // One neighbour search for all iterations: the iterates stay close to x (within the noise,
    // far less than t / 4), so a pool of the samples within 1.25 t of x holds every support
    // (a grown support searches the kd-tree itself).
    const PSS_sample_set_3& S = *m_samples;
    const Fit_view& view = fit_view_of(S);
    const double R = projection_pool_radius * m_t;
    const bool pooled = view.pool && view.pool->holds(x, R);
    thread_local Neighbor_pool pool;
    thread_local std::vector<Neighbor> found;
    std::optional<Fit_context> context;
    if (!pooled) {
      pool.fill(S, x, R, found);
      context.emplace(S, pool);
    }
    PSS_projection r;
    Vector3 q = start ? *start : x;
    unsigned flags = 0, all_flags = 0;
    Algebraic_sphere s;
    r.flags = NOT_CONVERGED;
    for (int it = 1; it <= m_max_iterations; ++it) {
      s = primitive(q, flags);
      all_flags |= flags;
      const Vector3 qn = s.project(x);
      r.iterations = it;
      const double move = (qn - q).norm();
      q = qn;
      if (!std::isfinite(move)) { q = x; break; }
      if (move <= m_tolerance) { r.flags = 0; break; }
    }
    r.flags |= all_flags;  // what any iteration needed
    r.point = q;
    r.normal = s.normal(q);
    return r;
  }

  // ---- kernel-typed interface ----------------------------------------------------
  /// The implicit function (model of CGAL's `ImplicitFunction` value semantics).
  FT operator()(const Point_3& p) const { return FT(evaluate(to_vector3(p)).value); }
  Point_3 project(const Point_3& p) const { return to_point(project(to_vector3(p)).point); }
  Vector_3 normal(const Point_3& p) const { const Vector3 n = evaluate(to_vector3(p)).normal; return Vector_3(n.x(), n.y(), n.z()); }

  static Vector3 to_vector3(const Point_3& p) { return NLPSS::to_vector3(p); }
  static Point_3 to_point(const Vector3& v) { return Point_3(v.x(), v.y(), v.z()); }

protected:
  void reset_scale(Length t)
  {
    t.check_positive("the scale t");
    const double old = m_t;
    m_t = t.resolve(m_samples->average_spacing());
    m_tolerance *= m_t / old;
  }
  const Derived& derived() const { return static_cast<const Derived&>(*this); }

  // Fallback plane: weighted centroid and normalized weighted mean normal (nearest sample's
  // normal if the mean normal vanishes).
  Algebraic_sphere fallback_plane(const Vector3& q, const Neighborhood& nb, unsigned& flags) const
  {
    flags |= PLANE_FALLBACK;
    double W = 0; Vector3 c = Vector3::Zero(), n = Vector3::Zero();
    std::size_t nearest = 0;
    for (std::size_t i = 0; i < nb.y.size(); ++i) {
      const double w = pss_weight(nb.d2[i]) * nb.m[i] + 1e-30;
      W += w; c += w * nb.y[i]; n += w * nb.n[i];
      if (nb.d2[i] < nb.d2[nearest]) nearest = i;
    }
    c /= W;
    if (n.norm() < 1e-6 * W) n = nb.n[nearest];
    return Algebraic_sphere::plane(q, nb.radius, c, n.normalized());
  }

  static constexpr double projection_pool_radius = 1.25;  // in units of t

  std::shared_ptr<const PSS_sample_set_3> m_samples;
  double m_t = 0;
  double m_tolerance = 0;
  int m_max_iterations = 30;
  std::size_t m_k = 8;
};

} // namespace internal
} // namespace NLPSS
} // namespace CGAL

#endif
