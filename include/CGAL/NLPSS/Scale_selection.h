// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_NLPSS_SCALE_SELECTION_H
#define CGAL_NLPSS_SCALE_SELECTION_H

// The scales the data decides: a local model's scale chosen by cross-validation, and what
// the scores say about the noise. Used by the NLPSS for its fallback (the local model where
// no similar patch is found) and reported by `nlpss info`.

#include <CGAL/PSS_sample_set_3.h>
#include <CGAL/NLPSS/parameters.h>
#include <CGAL/NLPSS/internal/Local_PSS_base.h>
#include <CGAL/NLPSS/internal/parallel_for.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

namespace CGAL {
namespace NLPSS {

/// \ingroup PkgNLPSSRef
/// One candidate scale and its cross-validation score.
struct Scale_score
{
  double scale = 0;   ///< the candidate scale t (absolute)
  double cv_rms = 0;  ///< RMS of the samples' residuals to the surface fitted without them
  double self_influence = 0;  ///< mean weight of a sample in its own fit (`select_local_scale()`; 0 otherwise)
  double error_rms = 0;  ///< estimated RMS error of a sample's projection, up to a common offset (`select_local_scale()`; 0 otherwise)
};

/*!
\ingroup PkgNLPSSRef
\brief A local model's scale chosen by cross-validation, with the scores that chose it.

Each of a few thousand query samples p_i (a deterministic subsample) is predicted by the
local model fitted at every candidate scale t <em>without</em> it: the residual is the height
of p_i above the primitive fitted at its footprint on the coarse surface, along the coarse
normal. Its mean square is the noise variance plus the mean squared error of the model at t,
so the minimum over t is the scale with the smallest error, and the minimum itself is the
RMS with which the model predicts a sample (noise plus model error).

Two things make the residual independent of the sample's own noise, without which the score
prefers the smallest scales on noisy data (measured: the best-scale choice moves from 9 to 2
average spacings on a sphere with relief at a noise of 0.5 % of the diagonal):
- the primitive is fitted at the footprint, not at p_i: weights centred on a noisy point
  select the neighbours on its side of the surface;
- the fit uses normals that do not depend on p_i: normals given with the input are usually
  estimated from neighbourhoods that contain p_i (jet or PCA fits), and they tilt towards its
  noise. The fits of the score use PCA normals of the `pca_neighbors` nearest samples,
  re-estimated without p_i for the samples whose neighbourhood contains it.
*/
struct Scale_selection
{
  std::vector<Scale_score> scores;  ///< every candidate scored (by `select_local_scale()`: those of its last pass), in increasing scale
  double scale = 0;                 ///< the chosen scale (absolute)
  double prediction_rms = 0;        ///< the score at the chosen scale
  std::size_t queries = 0;          ///< number of query samples scored
  bool automatic = true;            ///< false: the scale was given, only scored
  double pilot_scale = 0;           ///< the scale of the surface the footprints are on (absolute; for the NLPSS's fallback, t0)
};

/// The largest default candidate of `select_local_scale()`, in average spacings.
constexpr double largest_local_scale_candidate = 32;

namespace internal {

// PCA normals of the k nearest samples (the sample included, as normal estimators do),
// oriented like the samples' normals, and the same estimate without one given sample.
class Independent_normals
{
public:
  template <class ConcurrencyTag>
  void build(const PSS_sample_set_3& S, std::size_t k, const Callback& callback = Callback())
  {
    m_S = &S;
    m_k = (std::min)(k, S.size() - 1);
    m_normals.resize(S.size());
    m_reach.resize(S.size());
    const bool done = parallel_for<ConcurrencyTag>(S.size(), [&](std::size_t j) {
      thread_local std::vector<Neighbor> nb;
      S.k_nearest(S.point(j), m_k + 1, nb);
      m_reach[j] = nb.back().second;
      m_normals[j] = estimate(j, nb, std::uint32_t(-1));
    }, callback);
    if (!done) throw Operation_cancelled();
  }

  const std::vector<Vector3>& normals() const { return m_normals; }

  // The normals' changes without each of `queries` (one list per query, by without()):
  // computed once for all the selections over the same queries.
  using Overrides = std::vector<std::pair<std::uint32_t, Vector3>>;
  template <class ConcurrencyTag>
  std::vector<Overrides> without_each(const std::vector<std::size_t>& queries, const Callback& callback = Callback()) const
  {
    std::vector<Overrides> r(queries.size());
    if (!parallel_for<ConcurrencyTag>(queries.size(), [&](std::size_t a) { without(queries[a], r[a]); }, callback))
      throw Operation_cancelled();
    return r;
  }

  // The samples whose neighbourhood contains sample i, with their normals estimated without it.
  void without(std::size_t i, std::vector<std::pair<std::uint32_t, Vector3>>& out) const
  {
    out.clear();
    thread_local std::vector<Neighbor> around, nb;
    // A sample j has i among its k nearest iff |p_i - p_j|^2 <= reach_j; the search radius
    // covers every j whose reach is at most 4 times the reach of i.
    m_S->radius_search(m_S->point(i), 2 * std::sqrt(m_reach[i]) + 1e-300, around);
    for (const auto& q : around) {
      if (q.first == i || !(q.second <= m_reach[q.first])) continue;
      m_S->k_nearest(m_S->point(q.first), m_k + 2, nb);
      out.emplace_back(q.first, estimate(q.first, nb, std::uint32_t(i)));
    }
  }

private:
  // The normal of sample j from the first k of its neighbours `nb` other than `skip`.
  Vector3 estimate(std::size_t j, const std::vector<Neighbor>& nb, std::uint32_t skip) const
  {
    Vector3 c = Vector3::Zero();
    std::size_t n = 0;
    for (const auto& q : nb)
      if (q.first != skip && n < m_k + 1) { c += m_S->point(q.first); ++n; }
    c /= double(n);
    Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
    std::size_t m = 0;
    for (const auto& q : nb)
      if (q.first != skip && m < n) { const Vector3 d = m_S->point(q.first) - c; C += d * d.transpose(); ++m; }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(C);
    Vector3 v = eig.eigenvectors().col(0);
    if (!v.allFinite() || !(v.norm() > 0.5)) return m_S->normal(j);
    return v.dot(m_S->normal(j)) < 0 ? Vector3(-v) : v;
  }

  const PSS_sample_set_3* m_S = nullptr;
  std::size_t m_k = 0;
  std::vector<Vector3> m_normals;
  std::vector<double> m_reach;  // squared distance to the k-th nearest other sample
};

// The fewest cell representatives that a surface is fitted over (else over the samples).
constexpr std::size_t min_cell_representatives = 64;

// The candidates of select_scale() whose cells of t / 7.5 (the pilot's proportion) are at
// least this many average spacings (t >= 15 s) are fitted over cell representatives of the
// samples with their independent normals, the query left out of its cell and the normals'
// changes without it applied to their cells' sums: their fits ran over thousands of samples
// (32 s: about 2700) and cost most of the selection. Scores over cells and over the samples
// agree to 0.1 % (doc/benchmarks.md, twenty-eighth run). Cells of one spacing (t >= 7.5 s,
// about one sample per cell at 8 s; tried before the curvature offset below) moved the bumpy
// sphere's choice (8.40 -> 8.38 s) for no time saved.
constexpr double score_cell_spacings = 2;
// The fewest samples per cell, on average, for a candidate to be scored over cells.
constexpr std::size_t min_score_cell_occupancy = 4;

// A candidate's cell representatives, with what leaving a sample out of its cell needs. The
// mean of a cell lies about H var / 2 inside a surface of mean curvature H (var: the
// tangential variance of its members), which a score over the means adds to every residual
// (32 s over cells of t / 7.5, 20 000 samples of the blob: +0.33 % RMS, enough to move the
// choice where the scores are flat); each representative is moved out by that offset,
// estimated from its members' normals: sum_j t(n_j) . t(p_j - mean) / 2m, t() the part in the
// cell's tangent plane (a normal tilts by the curvature times the tangential offset; the parts
// along the normal would add the members' noise).
struct Score_cells
{
  std::shared_ptr<const PSS_sample_set_3> reps;
  std::vector<std::uint32_t> cell_of;
  std::vector<Vector3> normal_sums, means;
  std::vector<Eigen::Matrix3d> np_sums;  // sum_j n_j p_j^T

  Score_cells(const PSS_sample_set_3& S, const std::vector<Vector3>& normals, double side)
  {
    auto cells = PSS_sample_set_3::cell_representatives_if_usable(S, side, min_cell_representatives, &cell_of,
                                                                   &normal_sums, &normals);
    // Cells of few samples (cubes that cut a noise band thicker than them into layers, 413k
    // samples at sigma 0.5 %: 1.5 per cell at 16 s) raised the samples' weights in their own
    // fits by 17 % and moved the choice; there the fits stay over the samples.
    if (!cells || S.size() < min_score_cell_occupancy * cells->size()) return;
    const std::size_t C = cells->size();
    means = cells->points();
    np_sums.assign(C, Eigen::Matrix3d::Zero());
    for (std::size_t j = 0; j < S.size(); ++j) np_sums[cell_of[j]] += normals[j] * S.point(j).transpose();
    std::vector<Vector3> p(C), n(C);
    std::vector<double> m(C);
    for (std::size_t c = 0; c < C; ++c) {
      m[c] = cells->mass(c);
      n[c] = cells->normal(c);
      p[c] = corrected(means[c], normal_sums[c], np_sums[c], m[c], n[c]);
    }
    try {
      reps = std::make_shared<const PSS_sample_set_3>(std::move(p), std::move(n), std::move(m));
    } catch (const Invalid_point_set&) {
      reps.reset();  // (the moved representatives rejected: the fits stay over the samples)
    }
  }

  // Representative c without sample i (position p, normal n), its normal sum `sum` (with the
  // changes of its other members' normals).
  Cell_downdate without(std::uint32_t c, const Vector3& sum, const Vector3& p, const Vector3& n) const
  {
    Cell_downdate d;
    d.set = reps.get();
    d.index = c;
    d.mass = reps->mass(c) - 1;
    if (d.mass > 0) {
      const Vector3 mean = (reps->mass(c) * means[c] - p) / d.mass, s = sum - n;
      d.normal = s.norm() > 1e-6 * d.mass ? Vector3(s.normalized()) : reps->normal(c);
      d.point = corrected(mean, s, np_sums[c] - n * p.transpose(), d.mass, d.normal);
    }
    return d;
  }

private:
  // sum_j n_j d_j^T = NP - (sum_j n_j) mean^T with d_j = p_j - mean; its trace less its part
  // along the unit normal u is the sum of the tangential products.
  static Vector3 corrected(const Vector3& mean, const Vector3& normal_sum, const Eigen::Matrix3d& np_sum, double m,
                           const Vector3& u)
  {
    const Eigen::Matrix3d A = np_sum - normal_sum * mean.transpose();
    return mean + ((A.trace() - u.dot(A * u)) / (2 * m)) * u;
  }
};

// Cross-validation score of `model` at every scale of `candidates` (absolute, increasing) on
// the query samples `queries`, whose footprints on the coarse surface are base[i] with unit
// normals base_n[i]; the chosen scale is the minimum of the scores (with `in_sample`, of the
// estimated error of a sample's own projection), refined by a parabola through its neighbours
// in log scale. With one candidate the selection only scores it.
template <class ConcurrencyTag, class LocalModel>
Scale_selection select_scale(const LocalModel& model, const std::vector<double>& candidates,
                             const std::vector<std::size_t>& queries, const std::vector<Vector3>& base,
                             const std::vector<Vector3>& base_n, const Independent_normals& normals,
                             const std::vector<Independent_normals::Overrides>& left_out_normals,
                             const Callback& callback = Callback(), bool in_sample = false,
                             double cell_spacings = score_cell_spacings)
{
  Scale_selection sel;
  sel.queries = queries.size();
  sel.automatic = candidates.size() > 1;
  const PSS_sample_set_3& S = model.samples();
  const std::size_t T = candidates.size(), Q = queries.size();
  std::vector<LocalModel> models;
  std::vector<std::optional<Score_cells>> cells(T);
  for (std::size_t k = 0; k < T; ++k) {
    const double t = candidates[k];
    models.push_back(model.at_scale(Length::absolute(t)));
    // Large candidates are fitted over cell representatives of their samples and independent
    // normals (see score_cell_spacings); the query's cell is downdated to leave it out.
    const double side = t / Parameters::default_coarse_cells_per_t0;
    if (side >= cell_spacings * S.average_spacing()) {
      cells[k].emplace(S, normals.normals(), side);
      if (cells[k]->reps) models.back() = model.over(cells[k]->reps, t);
    }
  }
  std::vector<double> r(T * Q, 0.0), r_in(in_sample ? T * Q : 0, 0.0);
  const bool done = parallel_for<ConcurrencyTag>(Q, [&](std::size_t a) {
    const std::size_t i = queries[a];
    const double height = (S.point(i) - base[a]).dot(base_n[a]);
    thread_local std::vector<std::pair<std::uint32_t, Vector3>> cell_normals;
    auto residuals = [&](const Fit_view& view, bool left_out, std::vector<double>& out) {
      Fit_context guard(view);
      for (std::size_t k = 0; k < T; ++k) {
        unsigned flags = 0;
        std::optional<Cell_downdate_context> down;
        std::optional<Fit_context> cell_view;
        if (left_out && cells[k] && cells[k]->reps) {
          // The sample's cell without it, and the cells of the samples whose normals change
          // without it with their normal sums changed accordingly.
          const Score_cells& C = *cells[k];
          const std::uint32_t c = C.cell_of[i];
          Vector3 own = C.normal_sums[c];
          cell_normals.clear();
          for (const auto& o : left_out_normals[a]) {
            const std::uint32_t cj = C.cell_of[o.first];
            const Vector3 delta = o.second - normals.normals()[o.first];
            if (cj == c) { own += delta; continue; }
            auto it = std::find_if(cell_normals.begin(), cell_normals.end(), [&](const auto& e) { return e.first == cj; });
            if (it == cell_normals.end()) cell_normals.emplace_back(cj, C.normal_sums[cj] + delta);
            else it->second += delta;
          }
          for (auto& e : cell_normals)
            e.second = e.second.norm() > 0 ? Vector3(e.second.normalized()) : C.reps->normal(e.first);
          Fit_view cv;
          cv.set = C.reps.get();
          cv.normal_overrides = &cell_normals;
          cell_view.emplace(cv);
          down.emplace(C.without(c, own, S.point(i), normals.normals()[i]));
        }
        const Algebraic_sphere s = models[k].primitive(base[a], flags);
        const double res = height - s.offset_along(base[a], base_n[a]);
        out[k * Q + a] = std::isfinite(res) ? res : 0.0;
      }
    };
    Fit_view view;
    view.set = &S;
    view.normals = &normals.normals();
    if (in_sample) residuals(view, false, r_in);  // the same fits with the sample (and the normals it is part of)
    view.left_out = std::uint32_t(i);
    view.normal_overrides = &left_out_normals[a];
    residuals(view, true, r);
  }, callback);
  if (!done) throw Operation_cancelled();
  // Winsorised mean squares: residuals beyond 5 robust standard deviations (outliers, samples
  // across a sharp edge from their footprint) count as that bound.
  std::vector<double> a(Q), ms(T), h(T, 0.0);
  for (std::size_t k = 0; k < T; ++k) {
    for (std::size_t q = 0; q < Q; ++q) a[q] = std::abs(r[k * Q + q]);
    std::nth_element(a.begin(), a.begin() + Q / 2, a.end());
    const double c = 5 * 1.4826 * a[Q / 2];
    double s = 0, sio = 0, soo = 0;
    for (std::size_t q = 0; q < Q; ++q) {
      const double x = (std::max)(-c, (std::min)(r[k * Q + q], c));
      s += x * x;
      if (in_sample) { sio += (std::max)(-c, (std::min)(r_in[k * Q + q], c)) * x; soo += x * x; }
    }
    ms[k] = s / double(Q);
    // A linear smoother's in-sample residual is (1 - h) times its leave-one-out residual, h the
    // sample's weight in its own fit.
    if (in_sample && soo > 0) h[k] = (std::max)(0.0, (std::min)(1.0, 1 - sio / soo));
    sel.scores.push_back({candidates[k], std::sqrt(ms[k])});
  }
  // What is ranked: the leave-one-out mean square (noise plus the prediction error), or the
  // error of the sample's own projection, (1 - h)^2 (ms - sigma^2) + h^2 sigma^2, with sigma^2
  // the lowest mean square (the prediction error at the best scale is a few per cent of it).
  std::vector<double> y = ms;
  if (in_sample) {
    const double s2 = *std::min_element(ms.begin(), ms.end());
    for (std::size_t k = 0; k < T; ++k) {
      y[k] = (1 - h[k]) * (1 - h[k]) * (ms[k] - s2) + h[k] * h[k] * s2;
      sel.scores[k].self_influence = h[k];
      sel.scores[k].error_rms = std::sqrt((std::max)(0.0, y[k]));
    }
  }
  std::size_t best = 0;
  for (std::size_t k = 1; k < T; ++k)
    if (y[k] < y[best]) best = k;
  sel.scale = candidates[best];
  sel.prediction_rms = sel.scores[best].cv_rms;
  if (best > 0 && best + 1 < T) {
    // Vertex of the parabola through the three ranked values around the minimum, in log t.
    const double x0 = std::log(candidates[best - 1]), x1 = std::log(candidates[best]), x2 = std::log(candidates[best + 1]);
    const double y0 = y[best - 1], y1 = y[best], y2 = y[best + 1];
    const double d = (x0 - x1) * (x0 - x2) * (x1 - x2);
    const double A = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / d;
    const double B = (x2 * x2 * (y0 - y1) + x1 * x1 * (y2 - y0) + x0 * x0 * (y1 - y2)) / d;
    if (A > 0) sel.scale = std::exp((std::max)(x0, (std::min)(x2, -B / (2 * A))));
  }
  return sel;
}

// min(count, N) sample indices, evenly spread over [0, N).
inline std::vector<std::size_t> query_samples(std::size_t N, std::size_t count)
{
  // The middle of each of `count` equal parts of [0, N), all of them if count >= N: an integer
  // stride took every sample for N < 2 count (20k samples scored 20 000 queries for 12 000).
  std::vector<std::size_t> q;
  if (count >= N) {
    for (std::size_t i = 0; i < N; ++i) q.push_back(i);
    return q;
  }
  for (std::uint64_t k = 0; k < count; ++k) q.push_back(std::size_t((2 * k + 1) * N / (2 * std::uint64_t(count))));
  return q;
}

// min(count, N) samples of S, evenly spread in the order of their distance to the centroid:
// spread over the surface, and the same samples for a rotated, scaled, translated or
// reordered copy of the input.
inline std::vector<std::size_t> spread_samples(const PSS_sample_set_3& S, std::size_t count)
{
  const std::size_t N = S.size();
  std::vector<std::pair<double, std::uint32_t>> key(N);
  for (std::size_t i = 0; i < N; ++i) key[i] = {(S.point(i) - S.centroid()).squaredNorm(), std::uint32_t(i)};
  std::sort(key.begin(), key.end());
  std::vector<std::size_t> r;
  for (const std::size_t k : query_samples(N, count)) r.push_back(key[k].second);
  return r;
}

// Candidate scales from 2 average spacings up to `largest` spacings, in ratio sqrt 2.
inline std::vector<double> candidate_scales(double spacing, double largest)
{
  std::vector<double> c;
  for (double t = 2; t < largest * (1 + 1e-9); t *= std::sqrt(2.0)) c.push_back(t * spacing);
  return c;
}


// The pilot surface of select_local_scale() at scale t: the model over cell representatives of
// side t / 7.5 (the coarse surface's default proportion, `Parameters::default_coarse_cells_per_t0`),
// where a cell is at least a spacing and `min_cell_representatives` remain, else over the
// samples. The pilot only places the footprints; over cells its projections fit about 50 times
// fewer neighbours.
template <class LocalModel>
LocalModel pilot_surface(const LocalModel& model, double t)
{
  const PSS_sample_set_3& S = model.samples();
  const double cell = t / Parameters::default_coarse_cells_per_t0;
  if (cell >= S.average_spacing())
    if (auto reps = PSS_sample_set_3::cell_representatives_if_usable(S, cell, min_cell_representatives))
      return model.over(std::move(reps), t);
  return model.at_scale(Length::absolute(t));
}

} // namespace internal

/// The footprints' scale of `select_local_scale()`'s last pass, as a multiple of the first
/// pass's choice (unless the input has thin parts).
constexpr double local_scale_pilot_factor = 2;
/// The smallest footprints' scale of `select_local_scale()`'s last pass, in average spacings
/// (the footprints' scale of its thin-part pass).
constexpr double local_scale_pilot_min = 11;
/// The largest footprints' scale of `select_local_scale()`'s last pass, in average spacings.
constexpr double local_scale_pilot_max = 22;
/// The last pass of `select_local_scale()` scores this many times the first pass's queries,
/// over the candidates within a factor `local_scale_refinement_span` of the choice so far.
constexpr std::size_t local_scale_refinement_queries = 3;
/// See `local_scale_refinement_queries`.
constexpr double local_scale_refinement_span = 2;
/// `select_local_scale()` takes the input for thin parts where the lowest score over footprints
/// at `local_scale_pilot_min` is below this fraction of the lowest over footprints at t0.
constexpr double local_scale_thin_part_ratio = 0.8;

/*!
\ingroup PkgNLPSSRef
\brief The scale of a local model chosen from the data alone: the cross-validated scale of
`Scale_selection`, scored at query samples whose footprints are their projections onto the
model at a pilot scale.

The pilot must be smooth, or its noisy normals bias the choice toward small scales (measured:
the ridged torus at a noise of 0.25 % of the diagonal chose 3.6 s over footprints at 8 s,
4.1 s at 22 s, its best 4 s), but not so smooth that it blurs thin parts (the elephant at 1 %:
5.1 s at 22 s against its best 8 s, with residuals 1.8 times the noise at every scale). Three
passes:
- every candidate at `queries` samples, footprints at the NLPSS's default coarse scale
  (`Parameters::t0`, 22 average spacings);
- thin parts: the candidates up to `local_scale_pilot_min` spacings (the cheap ones) at the
  same samples, footprints at `local_scale_pilot_min`. If its lowest score is below
  `local_scale_thin_part_ratio` times the first pass's (measured 0.58-0.76 on the elephant,
  0.88-1.00 on 25 other cases), its choice and pilot are kept; otherwise the pilot becomes
  `local_scale_pilot_factor` times the first choice, within [`local_scale_pilot_min`,
  `local_scale_pilot_max`] spacings (the first pilot when that is within 10 % of it);
- the choice: the candidates within a factor `local_scale_refinement_span` of the choice so
  far, at `local_scale_refinement_queries` times as many samples, over the pilot's footprints,
  ranked by the error of a sample's own projection rather than by the leave-one-out score. The
  projection includes the sample: with h its weight in its own fit (the self-influence, from
  the fits with and without it: the in-sample residual of a linear smoother is 1 - h times the
  leave-one-out one), the error is (1 - h)^2 (score^2 - sigma^2) + h^2 sigma^2, sigma^2 taken as
  the lowest score squared. The leave-one-out score alone misses the h^2 sigma^2, largest at
  small scales, and chose below the best scale in most cases.

Each pilot is the model over cell representatives of a seventh and a half of its scale (as the
NLPSS's coarse surface is): it only places the footprints, and over cells its projections fit
about 50 times fewer neighbours. The candidates of 15 average spacings and more are scored over
cell representatives of the same proportion too, each moved out of the inward offset of a
cell's mean on a curved surface, the query left out of its cell (their scores are those over
the samples to 0.1 %).

Where the scores are flat near their minimum, 4000 queries leave the choice to their noise; the
last pass pays for more queries only near the minimum. The result is the last pass's selection
(`Scale_selection::scores` are its candidates, with `Scale_score::self_influence` and
`Scale_score::error_rms`), with its pilot scale.

Use it as `model.at_scale(NLPSS::Length::absolute(select_local_scale(model).scale))`; the
scale `model` was built with is not used. `candidates` are absolute and increasing; by default
2 to 32 average spacings in ratio sqrt 2. `callback`, if given, is called with the progress in
[0, 1] (about 200 times per pass, from the calling thread); returning false stops the
selection, which then throws `Operation_cancelled`. Throws `Invalid_parameter` for a
non-positive or non-finite candidate.
*/
template <class ConcurrencyTag = CGAL::Parallel_if_available_tag, class LocalModel>
Scale_selection select_local_scale(const LocalModel& model, std::vector<double> candidates = {},
                                   std::size_t queries = 4000,
                                   const std::function<bool(double)>& callback = std::function<bool(double)>())
{
  const PSS_sample_set_3& S = model.samples();
  if (candidates.empty()) candidates = internal::candidate_scales(S.average_spacing(), largest_local_scale_candidate);
  for (const double t : candidates)
    if (!(t > 0) || !std::isfinite(t)) throw Invalid_parameter("select_local_scale: candidate scales must be positive and finite");
  std::sort(candidates.begin(), candidates.end());
  // The last pass's queries; every local_scale_refinement_queries-th of them is the first's.
  const std::vector<std::size_t> q2 = internal::spread_samples(S, local_scale_refinement_queries * queries);
  std::vector<std::size_t> q1;
  for (std::size_t a = 0; a < q2.size(); a += local_scale_refinement_queries) q1.push_back(q2[a]);
  // Progress: the normals and their changes without each query, then each pass's footprints
  // and scores (the thin-part pass scores the cheap candidates, the last one about 5
  // candidates at 3 times the queries, each fit twice).
  const internal::Stage_callbacks stages(callback, {0.08, 0.12, 0.02, 0.25, 0.02, 0.04, 0.05, 0.42});
  internal::Independent_normals normals;
  normals.build<ConcurrencyTag>(S, 18, stages[0]);
  const std::vector<internal::Independent_normals::Overrides> left_out2 = normals.without_each<ConcurrencyTag>(q2, stages[1]);
  std::vector<internal::Independent_normals::Overrides> left_out1;
  for (std::size_t a = 0; a < q2.size(); a += local_scale_refinement_queries) left_out1.push_back(left_out2[a]);
  const double s = S.average_spacing();
  auto select_over_pilot = [&](double pilot_scale, const std::vector<double>& tried, const std::vector<std::size_t>& q,
                               const std::vector<internal::Independent_normals::Overrides>& left_out, std::size_t stage,
                               bool in_sample) {
    const LocalModel pilot = pilot_surface(model, pilot_scale);
    std::vector<Vector3> base(q.size()), base_n(q.size());
    const bool done = internal::parallel_for<ConcurrencyTag>(q.size(), [&](std::size_t a) {
      const PSS_projection c = pilot.project(S.point(q[a]));
      const bool ok = c.point.allFinite() && c.normal.allFinite();
      base[a] = ok ? c.point : S.point(q[a]);
      base_n[a] = ok ? c.normal : S.normal(q[a]);
    }, stages[stage]);
    if (!done) throw Operation_cancelled();
    Scale_selection sel = internal::select_scale<ConcurrencyTag>(model, tried, q, base, base_n, normals, left_out,
                                                                 stages[stage + 1], in_sample);
    sel.pilot_scale = pilot_scale;
    return sel;
  };
  auto finished = [&](const Scale_selection& sel) {
    if (!stages.done(7)) throw Operation_cancelled();
    return sel;
  };
  const double t0 = Parameters().t0.resolve(s);
  const Scale_selection first = select_over_pilot(t0, candidates, q1, left_out1, 2, false);
  if (!first.automatic || q2.size() <= q1.size()) return finished(first);
  // Thin parts: over footprints at local_scale_pilot_min the lowest score falls well below the
  // lowest over footprints at t0 (measured 0.58-0.76 on the elephant, 0.88-1.00 on 25 other
  // cases). Only the candidates up to that pilot are scored there: the cheap ones.
  const double thin_pilot = local_scale_pilot_min * s;
  std::vector<double> small;
  for (const double t : candidates)
    if (t <= thin_pilot * (1 + 1e-9)) small.push_back(t);
  double centre = first.scale;
  double pilot = (std::max)(thin_pilot, (std::min)(local_scale_pilot_factor * first.scale, local_scale_pilot_max * s));
  if (small.size() >= 3) {
    const Scale_selection thin = select_over_pilot(thin_pilot, small, q1, left_out1, 4, false);
    if (thin.prediction_rms < local_scale_thin_part_ratio * first.prediction_rms) {
      centre = thin.scale;
      pilot = thin_pilot;
    }
  }
  if (std::abs(std::log(pilot / t0)) < std::log(1.1)) pilot = t0;
  std::vector<double> near;
  for (const double t : candidates)
    if (std::abs(std::log(t / centre)) <= std::log(local_scale_refinement_span) * (1 + 1e-9)) near.push_back(t);
  if (near.size() < 3) near = candidates;
  return finished(select_over_pilot(pilot, near, q2, left_out2, 6, true));
}
} // namespace NLPSS
} // namespace CGAL

#endif
