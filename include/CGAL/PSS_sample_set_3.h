// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_PSS_SAMPLE_SET_3_H
#define CGAL_PSS_SAMPLE_SET_3_H

#include <CGAL/NLPSS/exceptions.h>
#include <CGAL/NLPSS/named_parameters.h>

#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/compute_average_spacing.h>
#include <CGAL/mst_orient_normals.h>
#include <CGAL/property_map.h>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <nanoflann.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace CGAL {

namespace NLPSS {
using Vector3 = Eigen::Vector3d;
/// A point of any CGAL kernel (or anything with `x()`, `y()`, `z()`) in double precision.
template <class Point>
Vector3 to_vector3(const Point& p)
{
  return Vector3(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
}
/// One neighbour found by a search: sample index and squared distance.
struct Neighbor
{
  std::uint32_t first;  ///< the sample's index
  double second;        ///< its squared distance
  /// Uninitialised: the searches' result vectors grow without writing what they then
  /// overwrite (value-initialising pairs was 2.6 % of a construction's profile).
  Neighbor() {}
  /// The sample `index` at the squared distance `squared_distance`.
  Neighbor(std::uint32_t index, double squared_distance) : first(index), second(squared_distance) {}
};

namespace internal {
// The blend over the k nearest samples `nb` of a query (sorted by distance, as `k_nearest()`
// returns them): add(j, w) with w = (1 - d_j^2 / d_k^2)^2, zero at the k-th so that the blend
// is continuous in the query, or add(nearest, 1) if all k are equidistant (or the distances
// overflow). False, and no call, if `nb` is empty.
template <class Add>
bool blend_nearest(const std::vector<Neighbor>& nb, Add&& add)
{
  if (nb.empty()) return false;
  const double dk2 = nb.back().second;
  bool any = false;
  for (const Neighbor& q : nb) {
    const double a = dk2 > 0 ? 1 - q.second / dk2 : 0;
    if (a > 0) { add(q.first, a * a); any = true; }
  }
  if (!any) add(nb.front().first, 1.0);
  return true;
}
} // namespace internal
} // namespace NLPSS

/*!
\ingroup PkgNLPSSRef

\brief The oriented samples every point set surface model of this package is defined over.

Copies the points and normals of the input into double precision arrays (nothing the user
gave is modified), normalizes the normals, builds a 3D kd-tree (nanoflann) and computes the
<em>average spacing</em> `s`, the unit of every scale in this package:
`s = CGAL::compute_average_spacing(points, 6)`, i.e. the mean over all samples of the
average distance to their 6 nearest neighbours (CGAL counts the query sample itself, so
`s` is 6/7 of the mean distance to the 6 nearest other samples).

The set is immutable after construction; models share it through a `std::shared_ptr`, so
they are cheap to copy and const member functions are thread safe.

<b>Normal orientation.</b> Built from a range (the constructor with named parameters, which
every function of this package that takes a point range calls), the set checks that the
normals given are consistently oriented: `normal_orientation_disagreement()`, the fraction of
close neighbour pairs with opposite normals, must not exceed
`maximum_normal_orientation_disagreement`, else `NLPSS::Inconsistent_normal_orientation` is
thrown (an `NLPSS::Invalid_point_set`), unless the named parameter
`NLPSS::parameters::reorient_normals(true)` asks for re-orientation with
`CGAL::mst_orient_normals()`. The constructors from arrays take the normals as they are.

\throws CGAL::NLPSS::Invalid_point_set if the input has fewer than
`minimum_number_of_samples` samples, a NaN or infinite coordinate, a zero, NaN or infinite
normal, all samples at one point, or all samples on one line; built from a range, also if the
normals are not consistently oriented (`NLPSS::Inconsistent_normal_orientation`).
*/
class PSS_sample_set_3
{
public:
  /// Positions and normals (`Eigen::Vector3d`).
  using Vector3 = NLPSS::Vector3;
  /// A search result: sample index and squared distance.
  using Neighbor = NLPSS::Neighbor;

  /// The smallest accepted point set: the support rule of the models needs 8 neighbours.
  static constexpr std::size_t minimum_number_of_samples = 8;

  /// The largest `normal_orientation_disagreement()` accepted from a range: 0.3. Measured on
  /// the test shapes (the user manual, section "Bad Input"): consistently oriented normals give
  /// at most 0.21 (jet normals at noise 1% of the diagonal on a facade whose recesses are
  /// shallower than the noise), random signs 0.5 whatever the shape.
  static constexpr double maximum_normal_orientation_disagreement = 0.3;
  /// The samples of which `normal_orientation_disagreement()` looks at the neighbours (at most).
  static constexpr std::size_t orientation_check_samples = 4096;
  /// The number of nearest neighbours of each of them that `normal_orientation_disagreement()` pairs it with.
  static constexpr std::size_t orientation_check_neighbors = 6;
  /// The neighbours `reorient_normals(true)` hands to `CGAL::mst_orient_normals()`.
  static constexpr unsigned int reorientation_neighbors = 18;

  /*!
  Builds the sample set from a range with a point and a normal property map.
  \tparam PointRange a model of `ConstRange`.
  \param points the input samples.
  \param np named parameters among `point_map`, `normal_map` (required: this package
  needs oriented normals; estimate them with `CGAL::jet_estimate_normals()` and orient them
  with `CGAL::mst_orient_normals()` first) and `NLPSS::parameters::reorient_normals()`
  (default false: inconsistently oriented normals throw; true: they are re-oriented here).
  \throws NLPSS::Inconsistent_normal_orientation if the normals are not consistently
  oriented (see `normal_orientation_disagreement()`) and re-orientation was not asked for.
  */
  template <typename PointRange, typename NamedParameters = parameters::Default_named_parameters>
  explicit PSS_sample_set_3(const PointRange& points,
                            const NamedParameters& np = parameters::default_values())
  {
    using NP_helper = Point_set_processing_3_np_helper<PointRange, NamedParameters>;
    static_assert(NP_helper::has_normal_map(),
                  "NLPSS needs oriented normals: pass CGAL::parameters::normal_map(...)");
    auto point_map = NP_helper::get_const_point_map(points, np);
    auto normal_map = NP_helper::get_normal_map(points, np);
    std::vector<Vector3> p, n;
    p.reserve(std::distance(points.begin(), points.end()));
    n.reserve(p.capacity());
    for (const auto& v : points) {
      const auto& q = get(point_map, v);
      const auto& m = get(normal_map, v);
      p.emplace_back(CGAL::to_double(q.x()), CGAL::to_double(q.y()), CGAL::to_double(q.z()));
      n.emplace_back(CGAL::to_double(m.x()), CGAL::to_double(m.y()), CGAL::to_double(m.z()));
    }
    init(std::move(p), std::move(n));
    const bool reorient = parameters::choose_parameter(
        parameters::get_parameter(np, internal_np::nlpss_reorient_normals), false);
    if (reorient) {
      reorient_normals();
      return;
    }
    const double d = normal_orientation_disagreement();
    if (d > maximum_normal_orientation_disagreement)
      throw NLPSS::Inconsistent_normal_orientation(d, maximum_normal_orientation_disagreement);
  }

  /// Builds the sample set from arrays of positions and (oriented, not necessarily unit) normals.
  PSS_sample_set_3(std::vector<Vector3> points, std::vector<Vector3> normals)
  {
    init(std::move(points), std::move(normals));
  }

  /*!
  The cell representatives of `S`: the samples binned in the cubes of side `cell`, and within
  a cube by the direction of their normals (a sample joins the first bin of its cube whose
  first normal is within 60 degrees of its own, else opens a new one: the two sides of a thin
  structure stay apart), each bin replaced by the mean of its positions and normals with the
  number of its samples as its mass (the models weigh a sample's kernel by its mass). A
  surface of scale t >> `cell` over them is the surface over `S` with t^2 / cell^2 fewer
  neighbours per fit. If given, `cell_of[i]` gets the representative of sample i and
  `normal_sums` the sum of every cell's normals (before normalisation): what a fit needs to
  leave one sample out of its cell. `normals`, if given (one per sample), are binned and
  averaged instead of the samples' own.
  */
  static std::shared_ptr<const PSS_sample_set_3> cell_representatives(const PSS_sample_set_3& S, double cell,
                                                                      std::vector<std::uint32_t>* cell_of = nullptr,
                                                                      std::vector<Vector3>* normal_sums = nullptr,
                                                                      const std::vector<Vector3>* normals = nullptr)
  {
    const std::vector<Vector3>& N = normals ? *normals : S.normals();
    if (N.size() != S.size()) throw NLPSS::Invalid_parameter("cell_representatives: one normal per sample is needed");
    // Bins by cones rather than by the axis and sign of a normal's largest coordinate: with
    // estimated normals a sheet whose normal is near a diagonal had its cubes split in two or
    // three (at 413k the fine cells of t1 / 3.75 were 19 % more; with them, RMS on the 29
    // benchmark cases -3.5 % (elephant, sigma 1 %) to +0.6 % (ridged torus, 0.5 %), lower in 21).
    std::vector<std::pair<std::uint64_t, std::uint32_t>> keys(S.size());
    for (std::size_t i = 0; i < S.size(); ++i) {
      const Vector3 c = (S.point(i) - S.bbox_min()) / cell;
      const std::uint64_t x = std::uint64_t(c.x()) & 0xfffff, y = std::uint64_t(c.y()) & 0xfffff, z = std::uint64_t(c.z()) & 0xfffff;
      keys[i] = {(x << 20 | y) << 20 | z, std::uint32_t(i)};
    }
    std::sort(keys.begin(), keys.end());
    std::vector<Vector3> p, n;
    std::vector<double> mass;
    if (cell_of) cell_of->resize(S.size());
    if (normal_sums) normal_sums->clear();
    struct Bin { Vector3 first_normal, sp, sn; double count; std::size_t first; };
    std::vector<Bin> bins;
    for (std::size_t a = 0; a < keys.size();) {
      std::size_t b = a;
      bins.clear();
      for (; b < keys.size() && keys[b].first == keys[a].first; ++b) {
        const std::uint32_t i = keys[b].second;
        const Vector3& ni = N[i];
        std::size_t j = 0;
        while (j < bins.size() && !(bins[j].first_normal.dot(ni) > 0.5)) ++j;  // cos 60 degrees
        if (j == bins.size()) bins.push_back({ni, Vector3::Zero(), Vector3::Zero(), 0.0, i});
        bins[j].sp += S.point(i);
        bins[j].sn += ni;
        bins[j].count += 1;
        if (cell_of) (*cell_of)[i] = std::uint32_t(p.size() + j);
      }
      for (const Bin& bin : bins) {
        if (normal_sums) normal_sums->push_back(bin.sn);
        p.push_back(bin.sp / bin.count);
        n.push_back(bin.sn.norm() > 1e-6 * bin.count ? Vector3(bin.sn) : N[bin.first]);
        mass.push_back(bin.count);
      }
      a = b;
    }
    auto r = std::make_shared<PSS_sample_set_3>(std::move(p), std::move(n), std::move(mass));
    return r;
  }

  /*!
  `cell_representatives()` where they can stand for `S`: at least `min_count` of them, not
  degenerate (all on a line, which the construction rejects); null otherwise, with `cell_of`
  and `normal_sums` cleared. Where a surface over the representatives is an optimisation, its
  fallback is the surface over `S` itself.
  */
  static std::shared_ptr<const PSS_sample_set_3> cell_representatives_if_usable(const PSS_sample_set_3& S, double cell,
                                                                                std::size_t min_count,
                                                                                std::vector<std::uint32_t>* cell_of = nullptr,
                                                                                std::vector<Vector3>* normal_sums = nullptr,
                                                                                const std::vector<Vector3>* normals = nullptr)
  {
    std::shared_ptr<const PSS_sample_set_3> r;
    if (cell > 0 && std::isfinite(cell)) {
      try {
        r = cell_representatives(S, cell, cell_of, normal_sums, normals);
        if (r->size() < min_count) r.reset();
      } catch (const NLPSS::Invalid_point_set&) {
        r.reset();
      }
    }
    if (!r) {
      if (cell_of) cell_of->clear();
      if (normal_sums) normal_sums->clear();
    }
    return r;
  }

  /// Builds a sample set whose samples carry masses (see `cell_representatives()`).
  PSS_sample_set_3(std::vector<Vector3> points, std::vector<Vector3> normals, std::vector<double> masses)
  {
    if (masses.size() != points.size()) throw NLPSS::Invalid_point_set("the number of masses differs from the number of points");
    for (double x : masses)
      if (!(x > 0) || !std::isfinite(x)) throw NLPSS::Invalid_point_set("masses must be finite and positive");
    init(std::move(points), std::move(normals));
    m_mass = std::move(masses);
  }

  /// A copy of `S` with its samples in `S.spatial_order()`: the same positions, normals,
  /// masses and spacing; sample k of the copy is sample `S.spatial_order()[k]` of `S`. Fits
  /// over it find their neighbours close in memory (at 413 000 samples, the coarse stage of
  /// NLPSS took 1.5 times as long over randomly ordered samples).
  static std::shared_ptr<const PSS_sample_set_3> spatially_ordered(const PSS_sample_set_3& S)
  {
    return std::shared_ptr<const PSS_sample_set_3>(new PSS_sample_set_3(S, Spatial_copy()));
  }

  PSS_sample_set_3(const PSS_sample_set_3&) = delete;
  PSS_sample_set_3& operator=(const PSS_sample_set_3&) = delete;

  /// The number of samples.
  std::size_t size() const { return m_points.size(); }
  /// The position of sample `i`.
  const Vector3& point(std::size_t i) const { return m_points[i]; }
  /// The unit normal of sample `i`.
  const Vector3& normal(std::size_t i) const { return m_normals[i]; }
  /// All positions, in the order of the input.
  const std::vector<Vector3>& points() const { return m_points; }
  /// All unit normals, in the order of the input.
  const std::vector<Vector3>& normals() const { return m_normals; }
  /// The mass of sample `i`: 1, but for cell representatives (see `cell_representatives()`).
  double mass(std::size_t i) const { return m_mass.empty() ? 1.0 : m_mass[i]; }
  /// Whether the normals were re-oriented (`NLPSS::parameters::reorient_normals(true)`).
  bool normals_reoriented() const { return m_reoriented; }

  /*!
  How inconsistently the normals are oriented: over every k-th sample (at most
  `orientation_check_samples` of them, deterministic) and its `orientation_check_neighbors`
  nearest samples, the fraction of the pairs whose normals are opposite (n_i . n_j < 0) among
  the pairs whose normals are nearly parallel or antiparallel (|n_i . n_j| > 1/2; pairs across a
  sharp edge of about 90 degrees tell nothing about orientation). At most 0.21 for
  consistently oriented normals on the test shapes, sharp edges included (0 for exact normals
  without noise; see the user manual, section "Bad Input"); 0.5 in expectation for random signs (for any shape:
  each counted pair is then opposite with probability 1/2). Normals flipped independently
  with probability q give about 2q(1 - q). A consistently flipped connected part (a scan
  oriented inwards) is seen only along its border. About 10 ms at 50 000 samples, 35 ms at 400 000.
  */
  double normal_orientation_disagreement() const
  {
    const std::size_t N = size();
    const std::size_t q = (std::min)(N, orientation_check_samples);
    std::size_t counted = 0, opposite = 0;
    std::vector<Neighbor> nb;
    for (std::size_t j = 0; j < q; ++j) {
      const std::size_t i = (j * N) / q;
      k_nearest(m_points[i], orientation_check_neighbors + 1, nb);
      std::size_t used = 0;
      for (const Neighbor& b : nb) {
        if (b.first == i || used == orientation_check_neighbors) continue;
        ++used;
        const double d = m_normals[i].dot(m_normals[b.first]);
        if (!(std::abs(d) > 0.5)) continue;
        ++counted;
        if (d < 0) ++opposite;
      }
    }
    return counted > 0 ? double(opposite) / double(counted) : 0.0;
  }

  /// The sample indices in a spatially coherent order (a Morton curve): loops over the
  /// samples in this order reuse the neighbourhoods of their predecessors from the caches.
  const std::vector<std::uint32_t>& spatial_order() const { return m_spatial_order; }
  /// The average spacing `s` (see the class documentation), the unit of all scales.
  double average_spacing() const { return m_spacing; }
  /// Length of the diagonal of the axis-aligned bounding box.
  double bbox_diagonal() const { return (m_max - m_min).norm(); }
  /// The minimum corner of the axis-aligned bounding box.
  const Vector3& bbox_min() const { return m_min; }
  /// The maximum corner of the axis-aligned bounding box.
  const Vector3& bbox_max() const { return m_max; }
  /// Centroid of the samples.
  const Vector3& centroid() const { return m_centroid; }

  /// All samples strictly closer than `radius` to `q`, in kd-tree order (deterministic).
  /// None if `q` has a NaN or infinite coordinate.
  void radius_search(const Vector3& q, double radius, std::vector<Neighbor>& out) const
  {
    out.clear();
    if (!q.allFinite()) return;
    Radius_result result{radius * radius, out};
    m_tree->findNeighbors(result, q.data(), nanoflann::SearchParams(32, 0, false));
    out.resize(result.n);
  }

  /// The `k` nearest samples of `q` (fewer if the set is smaller), sorted by distance; none
  /// if `q` has a NaN or infinite coordinate, or is so far that the squared distances overflow.
  void k_nearest(const Vector3& q, std::size_t k, std::vector<Neighbor>& out) const
  {
    if (!q.allFinite()) { out.clear(); return; }
    k = (std::min)(k, size());
    // No allocation for small k (the meshers' oracle calls make millions of these searches).
    constexpr std::size_t small = 32;
    std::uint32_t idx_small[small];
    double d2_small[small];
    std::vector<std::uint32_t> idx_big;
    std::vector<double> d2_big;
    std::uint32_t* idx = idx_small;
    double* d2 = d2_small;
    if (k > small) {
      idx_big.resize(k);
      d2_big.resize(k);
      idx = idx_big.data();
      d2 = d2_big.data();
    }
    nanoflann::KNNResultSet<double, std::uint32_t> result(k);
    result.init(idx, d2);
    m_tree->findNeighbors(result, q.data(), nanoflann::SearchParams());
    out.resize(result.size());
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = Neighbor(idx[i], d2[i]);
  }

  /// The index of the sample nearest to `q` and its squared distance (sample 0 and NaN if `q`
  /// has a NaN or infinite coordinate, infinity where the squared distances overflow).
  Neighbor nearest(const Vector3& q) const
  {
    if (!q.allFinite()) return Neighbor(0, std::numeric_limits<double>::quiet_NaN());
    std::uint32_t idx = 0;
    double d2 = 0;
    nanoflann::KNNResultSet<double, std::uint32_t> result(1);
    result.init(&idx, &d2);
    m_tree->findNeighbors(result, q.data(), nanoflann::SearchParams());
    if (result.size() == 0) return Neighbor(0, std::numeric_limits<double>::infinity());
    return Neighbor(idx, d2);
  }

private:
  // nanoflann's radius result set, but appending without a call per result (its push_back is
  // not inlined into the recursive search: 6 % of an NLPSS construction).
  struct Radius_result
  {
    double r2;
    std::vector<Neighbor>& out;
    std::size_t n = 0;
    void init() {}
    std::size_t size() const { return n; }
    bool full() const { return true; }
    double worstDist() const { return r2; }
    bool addPoint(double d2, std::uint32_t i)
    {
      if (d2 < r2) {
        if (n == out.size()) out.resize(n + n / 2 + 64);
        out[n++] = Neighbor(i, d2);
      }
      return true;
    }
  };
  struct Spatial_copy {};
  PSS_sample_set_3(const PSS_sample_set_3& S, Spatial_copy)
    : m_reoriented(S.m_reoriented), m_min(S.m_min), m_max(S.m_max), m_centroid(S.m_centroid), m_spacing(S.m_spacing)
  {
    const std::size_t N = S.size();
    m_points.resize(N);
    m_normals.resize(N);
    if (!S.m_mass.empty()) m_mass.resize(N);
    m_spatial_order.resize(N);
    for (std::size_t k = 0; k < N; ++k) {
      const std::uint32_t i = S.m_spatial_order[k];
      m_points[k] = S.m_points[i];
      m_normals[k] = S.m_normals[i];
      if (!m_mass.empty()) m_mass[k] = S.m_mass[i];
      m_spatial_order[k] = std::uint32_t(k);
    }
    build_tree();
  }
  void build_tree()
  {
    m_adaptor.pts = &m_points;
    // Leaves of 32 and Radius_result: the searches of thousands of samples (the fits'
    // candidate pools) 1.46 times as fast as with leaves of 10 and nanoflann's result set, the
    // 19 nearest 1.24 times (413k samples).
    m_tree.reset(new Tree(3, m_adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(32)));
    m_tree->buildIndex();
  }

  struct Adaptor
  {
    const std::vector<Vector3>* pts;
    std::size_t kdtree_get_point_count() const { return pts->size(); }
    double kdtree_get_pt(std::size_t i, std::size_t d) const { return (*pts)[i][d]; }
    template <class BBOX> bool kdtree_get_bbox(BBOX&) const { return false; }
  };
  using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Adaptor>,
                                                   Adaptor, 3, std::uint32_t>;

  void init(std::vector<Vector3> points, std::vector<Vector3> normals)
  {
    using NLPSS::Invalid_point_set;
    if (points.size() != normals.size())
      throw Invalid_point_set("the number of normals differs from the number of points");
    if (points.size() < minimum_number_of_samples)
      throw Invalid_point_set(std::to_string(points.size()) + " samples given, at least " +
                              std::to_string(minimum_number_of_samples) + " are needed");
    if (points.size() >= (std::size_t(1) << 31))
      throw Invalid_point_set("more than 2^31 samples");
    m_min = m_max = points[0];
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (!points[i].allFinite())
        throw Invalid_point_set("sample " + std::to_string(i) + " has a NaN or infinite coordinate");
      const double len = normals[i].norm();
      if (!std::isfinite(len) || len < 1e-12)
        throw Invalid_point_set("sample " + std::to_string(i) +
                                " has a zero, NaN or infinite normal (estimate and orient normals "
                                "first, e.g. CGAL::jet_estimate_normals + CGAL::mst_orient_normals)");
      normals[i] /= len;
      m_min = m_min.cwiseMin(points[i]);
      m_max = m_max.cwiseMax(points[i]);
      sum += points[i];
    }
    m_centroid = sum / double(points.size());
    if (!((m_max - m_min).norm() > 0))
      throw Invalid_point_set("all samples are at one point");
    // Collinearity: the covariance of the samples has rank 1.
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const auto& p : points) { const Vector3 d = p - m_centroid; cov += d * d.transpose(); }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov, Eigen::EigenvaluesOnly);
    const Eigen::Vector3d ev = eig.eigenvalues();
    if (!(ev[1] > 1e-14 * ev[2]))  // a width below 1e-7 of the length: rounding, not a surface
      throw Invalid_point_set("all samples lie on one line");

    m_points = std::move(points);
    m_normals = std::move(normals);
    build_tree();
    init_spatial_order();

    // The package's length unit, computed by CGAL itself so the definition is CGAL's exactly.
    using K = Simple_cartesian<double>;
    std::vector<K::Point_3> cp;
    cp.reserve(m_points.size());
    for (const auto& p : m_points) cp.emplace_back(p.x(), p.y(), p.z());
    m_spacing = CGAL::compute_average_spacing<Sequential_tag>(cp, 6);
    if (!(m_spacing > 0) || !std::isfinite(m_spacing))
      throw Invalid_point_set("the average spacing is zero: most samples are duplicated");
  }

  // 21 bits per axis of the position in the bounding box, interleaved.
  void init_spatial_order()
  {
    auto spread = [](std::uint64_t v) {  // bit i to bit 3i
      v &= 0x1fffff;
      v = (v | v << 32) & 0x1f00000000ffffULL;
      v = (v | v << 16) & 0x1f0000ff0000ffULL;
      v = (v | v << 8) & 0x100f00f00f00f00fULL;
      v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
      v = (v | v << 2) & 0x1249249249249249ULL;
      return v;
    };
    const Vector3 ext = (m_max - m_min).cwiseMax(Vector3::Constant(1e-300));
    std::vector<std::pair<std::uint64_t, std::uint32_t>> key(m_points.size());
    for (std::size_t i = 0; i < m_points.size(); ++i) {
      const Vector3 u = (m_points[i] - m_min).cwiseQuotient(ext) * 2097151.0;
      key[i] = {spread(std::uint64_t(u.x())) | spread(std::uint64_t(u.y())) << 1 | spread(std::uint64_t(u.z())) << 2,
                std::uint32_t(i)};
    }
    std::sort(key.begin(), key.end());
    m_spatial_order.resize(key.size());
    for (std::size_t i = 0; i < key.size(); ++i) m_spatial_order[i] = key[i].second;
  }

  // Re-orients m_normals with CGAL::mst_orient_normals: the part of the k-nearest-neighbour
  // graph that one call reaches (the one of the highest remaining sample), then the next part,
  // each part given the sign that most of its given normals agree with.
  void reorient_normals()
  {
    using K = Simple_cartesian<double>;
    using Item = std::tuple<K::Point_3, K::Vector_3, std::uint32_t>;
    std::vector<Item> rest;
    rest.reserve(size());
    for (std::size_t i = 0; i < size(); ++i) {
      const Vector3 &p = m_points[i], &n = m_normals[i];
      rest.emplace_back(K::Point_3(p.x(), p.y(), p.z()), K::Vector_3(n.x(), n.y(), n.z()), std::uint32_t(i));
    }
    const auto np = parameters::point_map(Nth_of_tuple_property_map<0, Item>()).normal_map(Nth_of_tuple_property_map<1, Item>());
    while (rest.size() > 2) {
      const unsigned int k = unsigned((std::min<std::size_t>)(reorientation_neighbors, rest.size() - 1));
      const auto end = CGAL::mst_orient_normals(rest, k, np);
      if (end == rest.begin()) break;  // cannot happen: the seed's part is oriented
      double agree = 0;
      for (auto it = rest.begin(); it != end; ++it) {
        const K::Vector_3& n = std::get<1>(*it);
        agree += m_normals[std::get<2>(*it)].dot(Vector3(n.x(), n.y(), n.z()));
      }
      const double sign = agree < 0 ? -1.0 : 1.0;
      for (auto it = rest.begin(); it != end; ++it) {
        const K::Vector_3& n = std::get<1>(*it);
        m_normals[std::get<2>(*it)] = sign * Vector3(n.x(), n.y(), n.z()).normalized();
      }
      rest.erase(rest.begin(), end);
    }
    m_reoriented = true;  // at most two samples left as given (a part of at most two samples)
  }

  std::vector<Vector3> m_points, m_normals;
  std::vector<std::uint32_t> m_spatial_order;
  std::vector<double> m_mass;  // empty: all 1
  bool m_reoriented = false;
  Vector3 m_min, m_max, m_centroid;
  double m_spacing = 0;
  Adaptor m_adaptor;
  std::unique_ptr<Tree> m_tree;
};

} // namespace CGAL

#endif // CGAL_PSS_SAMPLE_SET_3_H
