// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_NLPSS_POINT_SET_PROCESSING_H
#define CGAL_NLPSS_POINT_SET_PROCESSING_H

// The applications of paper section IV as CGAL-style free functions: filtering (IV.D),
// detail enhancement (eq. 12) and outlier detection (eq. 13). Each comes in two forms: one
// builds the APSS-based operator from the points, one takes an operator already built over
// exactly these points (any local model), so that its precomputation is reused.

#include <CGAL/Non_local_point_set_surface_3.h>
#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <algorithm>
#include <numeric>
#include <type_traits>
#include <vector>

namespace CGAL {
namespace NLPSS {
/// \ingroup PkgNLPSSAlgorithms
/// The construction's share of the progress reported by a free function that builds its own
/// operator: what follows it at the samples reads their results (0.03 of 26 s on the merged
/// Stanford bunny range scans, 362k samples).
constexpr double construction_progress_share = 0.998;

/*!
\ingroup PkgNLPSSAlgorithms
\brief What a filtering or detail-enhancement run did. Converts to `bool` (false: cancelled
by the callback, and then the points are unchanged).

A sample is <em>held back</em>, i.e. left at its input position with its input normal, when
its result is not finite or would move it farther than the bound `max(1, |beta|) t0` from its
input position (beta = 1 for filtering): such a result is an extrapolated fit (an isolated
outlier, a layer of a misregistered scan drawn onto another), not a point of the surface near
the sample.
*/
struct Point_set_processing_result
{
  bool completed = false;           ///< false if the callback cancelled
  std::size_t moved = 0;            ///< samples replaced by their result
  std::size_t held_back_far = 0;    ///< held back: the result is farther than the bound
  std::size_t held_back_not_finite = 0;  ///< held back: the result is not finite
  double t0 = 0;                    ///< the unit of the bound (the operator's t0)
  /// The number of samples held back, for both reasons.
  std::size_t held_back() const { return held_back_far + held_back_not_finite; }
  /// `completed`.
  explicit operator bool() const { return completed; }
};

namespace internal {

template <class PointRange, class NP>
struct Range_access
{
  using NP_helper = Point_set_processing_3_np_helper<PointRange, NP>;
  using Point_map = typename NP_helper::Point_map;
  using Point = typename boost::property_traits<Point_map>::value_type;
  using Geom_traits = typename NP_helper::Geom_traits;
  using Vector = typename Geom_traits::Vector_3;
};

template <class Surface, class PointRange>
void check_built_over(const Surface& s, const PointRange& points)
{
  if (std::size_t(std::distance(points.begin(), points.end())) != s.samples().size())
    throw Invalid_parameter("the operator was not built over these points (sizes differ)");
}

template <class NP>
Callback get_callback(const NP& np)
{
  return CGAL::parameters::choose_parameter(CGAL::parameters::get_parameter(np, internal_np::callback), Callback());
}

// Writes out positions and normals for every point; shared by filtering and enhancement.
template <class PointRange, class NP>
void write_back(PointRange& points, const NP& np, const std::vector<Vector3>& pos, const std::vector<Vector3>& nor)
{
  using A = Range_access<PointRange, NP>;
  auto point_map = A::NP_helper::get_point_map(points, np);
  auto normal_map = A::NP_helper::get_normal_map(points, np);
  std::size_t i = 0;
  for (auto it = points.begin(); it != points.end(); ++it, ++i) {
    put(point_map, *it, typename A::Point(pos[i].x(), pos[i].y(), pos[i].z()));
    if constexpr (A::NP_helper::has_normal_map())
      put(normal_map, *it, typename A::Vector(nor[i].x(), nor[i].y(), nor[i].z()));
  }
}

// Pi^t0(p_i) + beta_i (Pi(p_i) - Pi^t0(p_i)) for every sample: eq. (12), the detail of the
// result over S_t0 scaled by beta (beta = 1 is filtering). Samples whose result is not finite
// or farther than max(1, |beta|) t0 from their input are held back (see
// Point_set_processing_result).
template <class ConcurrencyTag, class Surface, class Beta>
Point_set_processing_result displaced_samples(const Surface& s, const Beta& beta, std::vector<Vector3>& pos,
                                              std::vector<Vector3>& nor, const Callback& cb)
{
  const std::size_t N = s.samples().size();
  pos.resize(N);
  nor.resize(N);
  std::vector<char> state(N, 0);  // 0 moved, 1 too far, 2 not finite
  Point_set_processing_result res;
  res.t0 = s.t0();
  res.completed = parallel_for<ConcurrencyTag>(
      N,
      [&](std::size_t i) {
        const double b = beta(i);
        const PSS_projection r = s.project_sample(i);
        const Vector3& c = s.base_point(i);
        pos[i] = c + b * (r.point - c);  // eq. (10) / eq. (12)
        // The blend in n^t0's orientation, the result in the sample's (see project_sample()).
        const Vector3& nb = s.base_normal(i);
        const Vector3 n = nb + b * ((r.normal.dot(nb) < 0 ? Vector3(-r.normal) : r.normal) - nb);
        nor[i] = n.norm() > 1e-12 ? Vector3(n.normalized()) : nb;
        if (nor[i].dot(s.samples().normal(i)) < 0) nor[i] = -nor[i];
        const double bound = (std::max)(1.0, std::abs(b)) * s.t0();
        if (!pos[i].allFinite() || !nor[i].allFinite()) state[i] = 2;
        else if (!((pos[i] - s.samples().point(i)).norm() <= bound)) state[i] = 1;
        if (state[i]) {
          pos[i] = s.samples().point(i);
          nor[i] = s.samples().normal(i);
        }
      },
      cb);
  for (char c : state) {
    if (c == 0) ++res.moved;
    else if (c == 1) ++res.held_back_far;
    else ++res.held_back_not_finite;
  }
  return res;
}

// The free functions that build their own operator: the APSS-based NLPSS over `points`,
// built over the first `construction_progress_share` of the callback's range, then
// run(operator, np with the rest of the range); cancelled() if the callback cancelled.
template <class ConcurrencyTag, class GT, class PointRange, class NP, class Run, class Cancelled>
auto build_then_run(const PointRange& points, const Parameters& prm, const NP& np, Run&& run, Cancelled&& cancelled)
{
  const Callback cb = get_callback(np);
  try {
    const Non_local_point_set_surface_3<GT, APSS_surface_3<GT>, ConcurrencyTag> s(
        std::make_shared<const PSS_sample_set_3>(points, np), prm, sub_callback(cb, 0, construction_progress_share));
    return run(s, np.callback(sub_callback(cb, construction_progress_share, 1)));
  } catch (const Operation_cancelled&) {
    return cancelled();
  }
}

} // namespace internal
} // namespace NLPSS

/*!
\ingroup PkgNLPSSAlgorithms
\brief Filtering: replaces every sample by its result on the NLPSS, Pi_NL(p_i) (eq. 10)
blended with the fallback where nothing similar was found, and its normal by the result's
normal, with an operator already built over exactly these points.
Keeps the number and the order of the points. No sample moves farther than t0: a sample
whose result would (an extrapolated fit, e.g. an isolated outlier) is held back, i.e. left
unchanged, and counted in the result; remove outliers first (`nlpss_remove_outliers()`).
\return what was done (false if the `callback` cancelled; the points are then unchanged).
*/
template <class ConcurrencyTag, class PointRange, class GT, class LM, class CT,
          class NamedParameters = parameters::Default_named_parameters>
NLPSS::Point_set_processing_result
nlpss_smooth_point_set(PointRange& points, const Non_local_point_set_surface_3<GT, LM, CT>& nlpss,
                       const NamedParameters& np = parameters::default_values())
{
  NLPSS::internal::check_built_over(nlpss, points);
  std::vector<NLPSS::Vector3> pos, nor;
  const auto res = NLPSS::internal::displaced_samples<ConcurrencyTag>(nlpss, [](std::size_t) { return 1.0; }, pos, nor,
                                                                      NLPSS::internal::get_callback(np));
  if (res) NLPSS::internal::write_back(points, np, pos, nor);
  return res;
}

/*!
\ingroup PkgNLPSSAlgorithms
\brief Filtering with the APSS-based NLPSS built from `points` with parameters `prm`.
\param points the samples, filtered in place.
\param prm the parameters of the NLPSS.
\param np `point_map`, `normal_map` (required), `callback` (progress in [0, 1], false cancels),
`NLPSS::parameters::reorient_normals()` (as for `PSS_sample_set_3`: the operator is built over
a re-oriented copy; the normals written back are those of the results, as always).
\throws NLPSS::Invalid_point_set, NLPSS::Invalid_parameter on bad input.
*/
template <class ConcurrencyTag, class PointRange, class NamedParameters = parameters::Default_named_parameters>
NLPSS::Point_set_processing_result nlpss_smooth_point_set(PointRange& points, const NLPSS::Parameters& prm,
                                                          const NamedParameters& np = parameters::default_values())
{
  using GT = typename NLPSS::internal::Range_access<PointRange, NamedParameters>::Geom_traits;
  return NLPSS::internal::build_then_run<ConcurrencyTag, GT>(
      points, prm, np, [&](const auto& s, const auto& rest) { return nlpss_smooth_point_set<ConcurrencyTag>(points, s, rest); },
      [] { return NLPSS::Point_set_processing_result(); });
}

/*!
\ingroup PkgNLPSSAlgorithms
\brief Detail enhancement (eq. 12): p_i becomes Pi^t0(p_i) + beta (Pi(p_i) - Pi^t0(p_i)), the
detail of the result over S_t0 scaled by beta (beta m_NL(p_i) n^t0 where the non-local term
holds). `beta` is a number or a readable property map from the range's value type to a
number: beta > 1 enhances, 0 to 1 smooths towards S_t0 (0 gives S_t0, 1 is filtering),
negative reverses. As in filtering, a sample whose result would move farther than
max(1, |beta|) t0 is held back.
*/
template <class ConcurrencyTag, class PointRange, class GT, class LM, class CT, class Beta,
          class NamedParameters = parameters::Default_named_parameters>
NLPSS::Point_set_processing_result
nlpss_enhance_point_set(PointRange& points, const Non_local_point_set_surface_3<GT, LM, CT>& nlpss,
                        const Beta& beta, const NamedParameters& np = parameters::default_values())
{
  NLPSS::internal::check_built_over(nlpss, points);
  std::vector<double> b;
  if constexpr (std::is_arithmetic<Beta>::value) {
    b.assign(nlpss.samples().size(), double(beta));
  } else {
    for (const auto& v : points) b.push_back(double(get(beta, v)));
  }
  for (double x : b)
    if (!std::isfinite(x)) throw NLPSS::Invalid_parameter("beta must be finite");
  std::vector<NLPSS::Vector3> pos, nor;
  const auto res = NLPSS::internal::displaced_samples<ConcurrencyTag>(nlpss, [&](std::size_t i) { return b[i]; }, pos, nor,
                                                                      NLPSS::internal::get_callback(np));
  if (res) NLPSS::internal::write_back(points, np, pos, nor);
  return res;
}

/// \ingroup PkgNLPSSAlgorithms
/// Detail enhancement with the APSS-based NLPSS built from `points` (named parameters as for filtering).
template <class ConcurrencyTag, class PointRange, class Beta, class NamedParameters = parameters::Default_named_parameters>
NLPSS::Point_set_processing_result nlpss_enhance_point_set(PointRange& points, const NLPSS::Parameters& prm,
                                                           const Beta& beta,
                                                           const NamedParameters& np = parameters::default_values())
{
  using GT = typename NLPSS::internal::Range_access<PointRange, NamedParameters>::Geom_traits;
  return NLPSS::internal::build_then_run<ConcurrencyTag, GT>(
      points, prm, np,
      [&](const auto& s, const auto& rest) { return nlpss_enhance_point_set<ConcurrencyTag>(points, s, beta, rest); },
      [] { return NLPSS::Point_set_processing_result(); });
}

/*!
\ingroup PkgNLPSSAlgorithms
\brief Outlier scores (eq. 13): |f(p_i)|, the distance of every sample to the result
(|m(p_i) - m_NL(p_i)| where the non-local term holds), in the order of the range. Samples far from any similar, well represented structure score high.
Returns an empty vector if the `callback` cancelled.
*/
template <class ConcurrencyTag, class GT, class LM, class CT>
std::vector<double> nlpss_outlier_scores(const Non_local_point_set_surface_3<GT, LM, CT>& nlpss,
                                         const NLPSS::internal::Callback& cb = NLPSS::internal::Callback())
{
  std::vector<double> score(nlpss.samples().size());
  if (!NLPSS::internal::parallel_for<ConcurrencyTag>(
          score.size(), [&](std::size_t i) { score[i] = std::abs(nlpss.value_at_sample(i)); }, cb))
    return std::vector<double>();
  return score;
}

namespace NLPSS {
/// \ingroup PkgNLPSSAlgorithms
/// The removal rule of `nlpss_remove_outliers()`: flags at most `percent` % of the samples,
/// only those whose score exceeds `fmax`, highest scores first (ties in sample order).
inline std::vector<char> select_outliers(const std::vector<double>& score, double percent, double fmax)
{
  const std::size_t N = score.size();
  std::vector<std::size_t> order(N);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return score[a] > score[b]; });
  const std::size_t max_removed = std::size_t(std::floor(percent / 100.0 * N));
  std::vector<char> removed(N, 0);
  for (std::size_t k = 0; k < max_removed && score[order[k]] > fmax; ++k) removed[order[k]] = 1;
  return removed;
}
} // namespace NLPSS

/*!
\ingroup PkgNLPSSAlgorithms
\brief Removes outliers in the manner of `CGAL::remove_outliers()`: the points with the
largest scores (eq. 13) are moved to the end of the range (the kept points keep their relative
order) and the iterator past the kept points is returned.

Named parameters (CGAL's own): `threshold_percent` (at most this percentage of the points is
removed, default 10), `threshold_distance` (only points whose score exceeds this f_max are
removed, default 0); give `threshold_percent(100)` and `threshold_distance(fmax)` for a pure
threshold. `callback` as usual; on cancellation nothing is moved and `points.end()` is returned.
*/
template <class ConcurrencyTag, class PointRange, class GT, class LM, class CT,
          class NamedParameters = parameters::Default_named_parameters>
typename PointRange::iterator nlpss_remove_outliers(PointRange& points, const Non_local_point_set_surface_3<GT, LM, CT>& nlpss,
                                                    const NamedParameters& np = parameters::default_values())
{
  NLPSS::internal::check_built_over(nlpss, points);
  const double percent = parameters::choose_parameter(parameters::get_parameter(np, internal_np::threshold_percent), 10.0);
  const double fmax = parameters::choose_parameter(parameters::get_parameter(np, internal_np::threshold_distance), 0.0);
  if (!(percent >= 0 && percent <= 100)) throw NLPSS::Invalid_parameter("threshold_percent must be in [0, 100]");
  if (!(fmax >= 0) || !std::isfinite(fmax)) throw NLPSS::Invalid_parameter("threshold_distance must be finite and >= 0");
  const std::vector<double> score = nlpss_outlier_scores<ConcurrencyTag>(nlpss, NLPSS::internal::get_callback(np));
  if (score.empty()) return points.end();
  const std::size_t N = score.size();
  const std::vector<char> removed = NLPSS::select_outliers(score, percent, fmax);
  // Kept points first in their order, then the removed ones (also in order).
  using Value = typename std::iterator_traits<typename PointRange::iterator>::value_type;
  std::vector<Value> copy(points.begin(), points.end());
  auto out = points.begin();
  std::size_t kept = 0;
  for (std::size_t k = 0; k < N; ++k)
    if (!removed[k]) { *out = copy[k]; ++out; ++kept; }
  for (std::size_t k = 0; k < N; ++k)
    if (removed[k]) { *out = copy[k]; ++out; }
  auto it = points.begin();
  std::advance(it, kept);
  return it;
}

/// \ingroup PkgNLPSSAlgorithms
/// Outlier removal with the APSS-based NLPSS built from `points` (and `NLPSS::parameters::reorient_normals()`).
template <class ConcurrencyTag, class PointRange, class NamedParameters = parameters::Default_named_parameters>
typename PointRange::iterator nlpss_remove_outliers(PointRange& points, const NLPSS::Parameters& prm,
                                                    const NamedParameters& np = parameters::default_values())
{
  using GT = typename NLPSS::internal::Range_access<PointRange, NamedParameters>::Geom_traits;
  return NLPSS::internal::build_then_run<ConcurrencyTag, GT>(
      points, prm, np, [&](const auto& s, const auto& rest) { return nlpss_remove_outliers<ConcurrencyTag>(points, s, rest); },
      [&] { return points.end(); });
}

} // namespace CGAL

#endif
