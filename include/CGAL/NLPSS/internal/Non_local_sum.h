// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_NLPSS_INTERNAL_NON_LOCAL_SUM_H
#define CGAL_NLPSS_INTERNAL_NON_LOCAL_SUM_H

// Eq. (9) and the sums of eq. (5): over the samples j outside the exclusion ball around the
// base point c, the similarity weights w_j = exp(-d^2(q, D_j) / h^2) of a query descriptor q
// against the descriptors D_j (eq. 8), and the weighted sums of per-sample values (stage two)
// or of the descriptors themselves (stage one of the two-stage estimator). One interface, the
// policy chosen at run time by `Parameters::sum`:
//   Exact_sum    every sample (O(N) per query);
//   Indexed_sum  the nearest patches in a PCA kd-tree, exactly, plus an unbiased systematic
//                subsample of the others;
//   Clustered_sum  a tree of descriptor clusters guided by a Gaussian model of each: the
//                heaviest exactly, those of nearly constant weight whole, the others sampled.

#include <CGAL/NLPSS/parameters.h>
#include <CGAL/NLPSS/internal/Descriptor_index.h>
#include <CGAL/NLPSS/internal/Descriptor_space.h>
#include <CGAL/NLPSS/internal/Fixed_radius_grid.h>
#include <CGAL/PSS_sample_set_3.h>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <functional>
#include <memory>
#include <vector>

namespace CGAL {
namespace NLPSS {

/// \ingroup PkgNLPSSRef
/// The sums of the non-local mean of eq.\ (5): sum w, sum w m and sum w^2.
struct Weighted_sum
{
  double weight = 0;    ///< sum w
  double weighted = 0;  ///< sum w m
  double weight2 = 0;   ///< sum w^2
  /// Adds the value `m` with the weight `w`.
  void add(double w, double m) { weight += w; weighted += w * m; weight2 += w * w; }
  /// Adds `count` values of sum `value_sum`, each with the weight `w`.
  void add_group(double w, double count, double value_sum) { weight += w * count; weighted += w * value_sum; weight2 += w * w * count; }
  /// The weighted mean (0 without weight).
  double mean() const { return weight > 0 ? weighted / weight : 0.0; }
  /// The effective number of samples (sum w)^2 / sum w^2.
  double effective_count() const { return weight2 > 0 ? weight * weight / weight2 : 0.0; }
};

namespace internal {

// A well-mixed 64-bit hash of v (splitmix64's finaliser): seeds of systematic samples.
inline std::uint64_t splitmix64(std::uint64_t v)
{
  std::uint64_t z = v + 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// What every sum is built over: the descriptors (P x N, structure of arrays), whether they are
// compared also rotated by 180 degrees (the reversed grid), the samples and the radius of the
// exclusion ball (samples closer than it to the base point get no weight), the similarity h
// and the per-sample values that sum() averages.
struct Sum_data
{
  const std::vector<float>* descriptors = nullptr;
  std::size_t N = 0;
  int P = 0;
  bool rotations = false;
  const PSS_sample_set_3* samples = nullptr;
  double exclusion = 0;
  double inv_h2 = 1;                 // 1 / h^2 of eq. (9)
  const double* values = nullptr;    // the values the sums average (stage two)
  // The samples by cubes of the exclusion radius (shared by the sums of both stages; needed by
  // the clustered sum where exclusion > 0).
  std::shared_ptr<const Fixed_radius_grid> exclusion_grid;
  const float* column(int k) const { return descriptors->data() + std::size_t(k) * N; }
  // The seed of a query's systematic samples: a hash of the sample nearest to the base point
  // c, so that the result is the same for a rotated, scaled or translated copy of the samples.
  std::uint64_t query_seed(const Vector3& c) const { return splitmix64(samples->nearest(c).first); }
};

class Non_local_sum
{
public:
  explicit Non_local_sum(const Sum_data& d) : m(d) {}
  virtual ~Non_local_sum() = default;
  // The sums of values[j] with weights exp(-||q - D_j||^2 / P * inv_h2) (eq. 8-9). `sample`:
  // the sample whose own query this is (its result is then the construction's), or none.
  virtual Weighted_sum sum(const float* q, const Vector3& c, std::size_t sample = no_sample) const = 0;
  // The weighted mean of the descriptors, written to out (q itself where no weight).
  virtual void mean_descriptor(const float* q, const Vector3& c, float* out, std::size_t sample = no_sample) const = 0;
  static constexpr std::size_t no_sample = std::size_t(-1);

  // The queries of the construction: every sample by its own descriptor D_i at its base point
  // centres[i], run in blocks (by default one sample each; a sum may group samples of similar
  // descriptors, so that what they visit is read once per block). Block b writes the sums of
  // its samples i to out[i], or their mean descriptors to column i of out (P x N).
  virtual std::size_t block_count() const { return m.N; }
  virtual void block_sums(std::size_t b, const Vector3* centres, Weighted_sum* out) const
  {
    thread_local std::vector<float> q;
    own_descriptor(b, q);
    out[b] = sum(q.data(), centres[b]);
  }
  virtual void block_mean_descriptors(std::size_t b, const Vector3* centres, float* out) const
  {
    thread_local std::vector<float> q, r;
    own_descriptor(b, q);
    r.resize(m.P);
    mean_descriptor(q.data(), centres[b], r.data());
    for (int k = 0; k < m.P; ++k) out[std::size_t(k) * m.N + b] = r[k];
  }

protected:
  void own_descriptor(std::size_t i, std::vector<float>& q) const
  {
    q.resize(m.P);
    for (int k = 0; k < m.P; ++k) q[k] = m.column(k)[i];
  }
  Sum_data m;
};

// Every sample; the distance loop runs over the structure-of-arrays layout (vectorised).
class Exact_sum : public Non_local_sum
{
public:
  explicit Exact_sum(const Sum_data& d) : Non_local_sum(d) {}

  Weighted_sum sum(const float* q, const Vector3& c, std::size_t = no_sample) const override
  {
    thread_local std::vector<double> w;
    weights(q, c, w);
    Weighted_sum s;
    for (std::size_t i = 0; i < m.N; ++i) s.add(w[i], m.values[i]);
    return s;
  }

  void mean_descriptor(const float* q, const Vector3& c, float* out, std::size_t = no_sample) const override
  {
    thread_local std::vector<double> w;
    weights(q, c, w);
    double sw = 0;
    for (std::size_t i = 0; i < m.N; ++i) sw += w[i];
    for (int k = 0; k < m.P; ++k) {
      if (!(sw > 0)) { out[k] = q[k]; continue; }
      const float* col = m.column(k);
      double acc = 0;
      for (std::size_t i = 0; i < m.N; ++i) acc += w[i] * col[i];
      out[k] = float(acc / sw);
    }
  }

  // The weights of every sample (0 in the exclusion ball).
  void weights(const float* q, const Vector3& c, std::vector<double>& w) const
  {
    const double inv_h2 = m.inv_h2;
    thread_local std::vector<float> d2, d2r;
    const std::size_t N = m.N;
    const int P = m.P;
    d2.assign(N, 0.f);
    for (int k = 0; k < P; ++k) {
      const float a = q[k];
      const float* col = m.column(k);
      float* acc = d2.data();
      for (std::size_t i = 0; i < N; ++i) { const float e = col[i] - a; acc[i] += e * e; }
    }
    if (m.rotations) {
      d2r.assign(N, 0.f);
      for (int k = 0; k < P; ++k) {
        const float a = q[P - 1 - k];
        const float* col = m.column(k);
        float* acc = d2r.data();
        for (std::size_t i = 0; i < N; ++i) { const float e = col[i] - a; acc[i] += e * e; }
      }
      for (std::size_t i = 0; i < N; ++i) d2[i] = (std::min)(d2[i], d2r[i]);
    }
    w.resize(N);
    const double scale = inv_h2 / double(P);  // eq. (8): d^2 = ||.||^2 / (2n+1)^2
    for (std::size_t i = 0; i < N; ++i) {
      const double e = double(d2[i]) * scale;
      w[i] = e < 40 ? std::exp(-e) : 0.0;  // eq. (9)
    }
    if (m.exclusion > 0) {
      thread_local std::vector<Neighbor> near;
      m.samples->radius_search(c, m.exclusion, near);
      for (const auto& p : near) w[p.first] = 0;
    }
  }
};

// The `max_candidates` patches nearest to the query in an orthogonal PCA projection of the
// descriptors (a kd-tree; the projection never increases distances), for the query and its
// rotation, ranked by their exact distance, plus a systematic subsample of `tail_samples` of
// the other patches with weights multiplied by the inverse sampling rate: an unbiased estimate
// of the rest of the sum, which matters where thousands of patches are similar (smooth parts)
// and the nearest ones are those sharing the query's noise. Candidates in index order, so sums
// are deterministic.
class Indexed_sum : public Non_local_sum
{
public:
  Indexed_sum(const Sum_data& d, const Parameters& prm)
    : Non_local_sum(d), m_PP(padded_size(d.P)), m_K(std::size_t(prm.max_candidates)), m_tail(std::size_t(prm.tail_samples))
  {
    m_rows.assign(std::size_t(m_PP) * m.N, 0.f);
    for (std::size_t i = 0; i < m.N; ++i)
      for (int k = 0; k < m.P; ++k) m_rows[i * m_PP + k] = (*m.descriptors)[std::size_t(k) * m.N + i];
    m_index.build(*m.descriptors, m.N, m.P, prm.index_dimension);
  }

  Weighted_sum sum(const float* q, const Vector3& c, std::size_t = no_sample) const override
  {
    thread_local std::vector<std::uint32_t> cand;
    thread_local std::vector<double> ws;
    weights(q, c, cand, ws);
    Weighted_sum s;
    for (std::size_t a = 0; a < cand.size(); ++a) s.add(ws[a], m.values[cand[a]]);
    return s;
  }

  void mean_descriptor(const float* q, const Vector3& c, float* out, std::size_t = no_sample) const override
  {
    thread_local std::vector<std::uint32_t> cand;
    thread_local std::vector<double> ws, acc;
    weights(q, c, cand, ws);
    const int P = m.P;
    double sw = 0;
    acc.assign(P, 0.0);
    for (std::size_t a = 0; a < cand.size(); ++a) {
      if (ws[a] == 0) continue;
      sw += ws[a];
      const float* r = &m_rows[std::size_t(cand[a]) * m_PP];
      for (int k = 0; k < P; ++k) acc[k] += ws[a] * r[k];
    }
    for (int k = 0; k < P; ++k) out[k] = sw > 0 ? float(acc[k] / sw) : q[k];
  }

private:
  void weights(const float* q, const Vector3& c, std::vector<std::uint32_t>& cand, std::vector<double>& w) const
  {
    const double inv_h2 = m.inv_h2;
    const std::size_t N = m.N;
    const int P = m.P;
    thread_local std::vector<float> qp, qr;  // the query and its rotation, padded
    qp.assign(m_PP, 0.f);
    std::copy_n(q, P, qp.begin());
    if (m.rotations) { qr.assign(m_PP, 0.f); std::reverse_copy(q, q + P, qr.begin()); }
    m_index.candidates(q, m_K, cand);
    if (m.rotations) {
      thread_local std::vector<std::uint32_t> c2;
      m_index.candidates(qr.data(), m_K, c2);
      cand.insert(cand.end(), c2.begin(), c2.end());
    }
    std::sort(cand.begin(), cand.end());
    cand.erase(std::unique(cand.begin(), cand.end()), cand.end());
    const std::size_t n_near = cand.size();
    std::size_t stride = 1;
    if (N > n_near + m_tail && m_tail > 0) {
      stride = (std::max<std::size_t>)(1, (N - n_near) / m_tail);
      const std::size_t offset = std::size_t(m.query_seed(c) % stride);
      for (std::size_t j = offset; j < N; j += stride)
        if (!std::binary_search(cand.begin(), cand.begin() + n_near, std::uint32_t(j))) cand.push_back(std::uint32_t(j));
    } else if (N > n_near) {
      // Small sets: all the other samples.
      cand.resize(N);
      std::vector<char> in(N, 0);
      for (std::size_t a = 0; a < n_near; ++a) in[cand[a]] = 1;
      std::size_t t = n_near;
      for (std::size_t j = 0; j < N; ++j) if (!in[j]) cand[t++] = std::uint32_t(j);
    }
    w.resize(cand.size());
    const double scale = inv_h2 / double(P);
    const double ex2 = m.exclusion * m.exclusion;
    for (std::size_t a = 0; a < cand.size(); ++a) {
      const std::uint32_t j = cand[a];
      if (ex2 > 0 && (m.samples->point(j) - c).squaredNorm() < ex2) { w[a] = 0; continue; }
      const float d2 = squared_distance(&m_rows[std::size_t(j) * m_PP], qp.data(), m.rotations ? qr.data() : nullptr, m_PP);
      const double e = double(d2) * scale;
      w[a] = e < 40 ? std::exp(-e) : 0.0;  // eq. (9)
      if (a >= n_near) w[a] *= double(stride);
    }
  }

  int m_PP;                   // the padded row length
  std::size_t m_K, m_tail;
  std::vector<float> m_rows;  // the descriptors row-major, padded
  Descriptor_index m_index;
};

// A tree of descriptor clusters that finds where a query's weight lies without visiting every
// sample. The descriptors are rotated into their principal axes (an orthonormal rotation:
// distances unchanged) and split into a binary tree (median splits along the coordinate of
// largest spread, down to leaf_size samples); every node keeps its size, mean and
// per-coordinate variance s_k^2. A node's weight is estimated by the expectation of the
// Gaussian weight under a Gaussian model of the node, times its size:
//   E[exp(-||q - y||^2 / H)] = prod_k (1 + 2 s_k^2 / H)^(-1/2) exp(-sum_k (q_k - mu_k)^2 / (H + 2 s_k^2)),
// H = h^2 (2n+1)^2. From the root, the node of largest estimated weight is split into its
// children, at most max_refinements times (768: where the weights are flat, at sigma 1 %, a
// coarse frontier leaves large nodes whose members' weights differ by orders of magnitude,
// and their systematic sample is then as noisy as a few dozen members; 192 splits gave the
// studded plane at 50k, sigma 1 %, +1.33 % RMS against the exact sum, 768 -0.02 %, and
// -2.2 % at 413k, for 7-13 % more construction time). The leaves of largest estimated weight are then
// summed exactly (exact_share of the estimate, at most max_exact_members samples). A node
// over which the weight hardly varies (the standard deviation of the log-weight under the
// model below max_log_weight_spread) is taken whole: its modelled weight times the sums of its
// members' values or descriptors, kept per node, minus its members in the exclusion ball.
// Every other node is summed by a systematic sample of its members (sampled_members in all,
// in proportion to the modelled weights) with their exact weights times the sampling stride:
// an unbiased estimate, as the model only guides there (used as the estimate of every node,
// it smoothed the relief shapes' result by 1-2 % against the exact sum). Without the whole
// nodes, a smooth shape whose patches are all alike (blob, 50k, sigma 0.5 %) was 2.7 % worse
// than the exact sum: its mean averages tens of thousands of samples, and a sample of a few
// thousand adds noise. The exclusion ball holds exactly; the query is compared with both
// rotations. The cost of a query is bounded independently of the number of samples.
// The construction runs the samples' own queries by leaves: one plan for the block (from its
// Gaussian), the distances of all its queries to the plan's candidates one matrix product, so
// that each candidate row is read once per block (at 413k samples the rows do not fit in the
// caches; one query at a time, stage one took 285 s, by blocks 37 s).
class Clustered_sum : public Non_local_sum
{
public:
  static constexpr std::size_t leaf_size = 64;
  static constexpr double exact_share = 0.9;
  static constexpr std::size_t max_exact_members = 3072;
  static constexpr std::size_t max_refinements = 768;
  static constexpr std::size_t sampled_members = 4096;

  explicit Clustered_sum(const Sum_data& d) : Non_local_sum(d), m_H(double(d.P) / d.inv_h2)
  {
    const std::size_t N = m.N;
    const int P = m.P;
    m_PP = padded_size(P);
    m_R = principal_axes(*m.descriptors, N, P).axes;
    std::vector<float> Y(N * P);
    Eigen::VectorXf xf(P);
    for (std::size_t i = 0; i < N; ++i) {
      for (int k = 0; k < P; ++k) xf[k] = m.column(k)[i];
      Eigen::Map<Eigen::VectorXf>(&Y[i * P], P) = m_R.transpose() * xf;
    }
    m_order.resize(N);
    for (std::size_t i = 0; i < N; ++i) m_order[i] = std::uint32_t(i);
    if (N > 0) build(Y, 0, N);
    m_leaf_begin.push_back(std::uint32_t(N));
    // Members in a deterministic random order within every leaf, so that the first members of
    // a leaf are a random sample of it (and contiguous in memory).
    // The leaves' members are first sorted by their descriptors, so that the sums do not depend
    // on the order of the samples.
    std::mt19937 rng(12345);
    for (std::size_t l = 0; l + 1 < m_leaf_begin.size(); ++l) {
      const auto b = m_order.begin() + m_leaf_begin[l], e = m_order.begin() + m_leaf_begin[l + 1];
      std::sort(b, e, [&](std::uint32_t u, std::uint32_t v) {
        const float* yu = &Y[std::size_t(u) * P];
        const float* yv = &Y[std::size_t(v) * P];
        const bool before = std::lexicographical_compare(yu, yu + P, yv, yv + P);
        return before || (!std::lexicographical_compare(yv, yv + P, yu, yu + P) && u < v);
      });
      std::shuffle(b, e, rng);
    }
    m_rows.assign(N * m_PP, 0.f);
    m_position.resize(N);
    for (std::size_t t = 0; t < N; ++t) {
      std::copy_n(&Y[std::size_t(m_order[t]) * P], P, &m_rows[t * m_PP]);
      m_position[m_order[t]] = std::uint32_t(t);
    }
    if (m.exclusion > 0) {
      std::vector<std::uint32_t> leaf_at(N);  // the leaf of every position
      for (std::size_t l = 0; l + 1 < m_leaf_begin.size(); ++l)
        for (std::uint32_t t = m_leaf_begin[l]; t < m_leaf_begin[l + 1]; ++t) leaf_at[t] = std::uint32_t(l);
      m_tree_x.resize(N); m_tree_y.resize(N); m_tree_z.resize(N);
      for (std::size_t t = 0; t < N; ++t) {
        const Vector3& p = m.samples->point(m_order[t]);
        m_tree_x[t] = p.x(); m_tree_y[t] = p.y(); m_tree_z[t] = p.z();
      }
      if (!m.exclusion_grid) throw Invalid_parameter("the clustered sum needs the exclusion grid");
      // The leaf and position of every sample in the grid's order: the exclusion balls read
      // them in sequence (looked up by sample, the random accesses were most of their cost).
      const Fixed_radius_grid& g = *m.exclusion_grid;
      m_exclusion_entry.resize(g.entries());
      for (std::uint32_t e = 0; e < g.entries(); ++e) {
        const std::uint32_t t = m_position[g.sample(e)];
        m_exclusion_entry[e] = {leaf_at[t], t};
      }
    }
    m_value_sum.assign(m_nodes.size(), 0.0);
    if (m.values) {
      m_tree_values.resize(N);
      for (std::size_t t = 0; t < N; ++t) m_tree_values[t] = m.values[m_order[t]];
      for (std::size_t id = 0; id < m_nodes.size(); ++id)
        for (std::uint32_t t = m_nodes[id].begin; t < m_nodes[id].end; ++t) m_value_sum[id] += m_tree_values[t];
    }
  }

  Weighted_sum sum(const float* q, const Vector3& c, std::size_t sample = no_sample) const override
  {
    Weighted_sum s;
    const float* y = rotated_query(q);
    run(y, 1, &c, leaf_of(c, sample), &s, nullptr, 0);
    return s;
  }

  void mean_descriptor(const float* q, const Vector3& c, float* out, std::size_t sample = no_sample) const override
  {
    const float* y = rotated_query(q);
    run(y, 1, &c, leaf_of(c, sample), nullptr, out, 1);
  }

  // The blocks are the leaves: up to leaf_size samples of similar descriptors, one plan.
  std::size_t block_count() const override { return m_leaf_begin.size() - 1; }

  void block_sums(std::size_t b, const Vector3* centres, Weighted_sum* out) const override
  {
    thread_local std::vector<Weighted_sum> s;
    thread_local std::vector<Vector3> c;
    block_centres(b, centres, c);
    s.assign(c.size(), Weighted_sum());
    run(&m_rows[std::size_t(m_leaf_begin[b]) * m_PP], c.size(), c.data(), b, s.data(), nullptr, 0);
    for (std::size_t a = 0; a < c.size(); ++a) out[m_order[m_leaf_begin[b] + a]] = s[a];
  }

  void block_mean_descriptors(std::size_t b, const Vector3* centres, float* out) const override
  {
    thread_local std::vector<Vector3> c;
    block_centres(b, centres, c);
    run(&m_rows[std::size_t(m_leaf_begin[b]) * m_PP], c.size(), c.data(), b, nullptr, out, m.N,
        &m_order[m_leaf_begin[b]]);
  }

private:
  struct Node
  {
    std::uint32_t begin, end;
    std::int32_t left = -1, right = -1;  // children (none for a leaf)
    std::uint32_t first_leaf = 0, last_leaf = 0;  // the leaves below, [first, last)
    double log_norm = 0;                 // sum_k log((1 + 2 s_k^2 / H)^(-1/2))
    double size() const { return double(end - begin); }
  };

  // What a block of queries sums: positions [begin, end) with their sampling factor (1 for
  // the leaves summed exactly), and the nodes taken whole.
  struct Plan
  {
    struct Range { std::uint32_t begin, end, offset; float factor; };  // offset: in the candidates
    std::vector<Range> ranges;
    std::vector<std::uint32_t> whole;
    std::uint32_t candidates = 0;
  };

  // The node over m_order[b, e) and its subtree; returns its index.
  std::int32_t build(const std::vector<float>& Y, std::size_t b, std::size_t e)
  {
    const int P = m.P;
    const std::int32_t id = std::int32_t(m_nodes.size());
    m_nodes.push_back(Node{std::uint32_t(b), std::uint32_t(e)});
    m_mu.resize(m_nodes.size() * m_PP, 0.f);
    m_a.resize(m_nodes.size() * m_PP, 0.f);
    m_s2.resize(m_nodes.size() * m_PP, 0.f);
    std::vector<double> mean(P, 0.0), var(P, 0.0);
    std::vector<float> lo(P, std::numeric_limits<float>::max()), hi(P, -std::numeric_limits<float>::max());
    for (std::size_t t = b; t < e; ++t) {
      const float* y = &Y[std::size_t(m_order[t]) * P];
      for (int k = 0; k < P; ++k) { mean[k] += y[k]; lo[k] = (std::min)(lo[k], y[k]); hi[k] = (std::max)(hi[k], y[k]); }
    }
    const double n = double(e - b);
    for (int k = 0; k < P; ++k) mean[k] /= n;
    for (std::size_t t = b; t < e; ++t) {
      const float* y = &Y[std::size_t(m_order[t]) * P];
      for (int k = 0; k < P; ++k) { const double z = y[k] - mean[k]; var[k] += z * z; }
    }
    Node nd{std::uint32_t(b), std::uint32_t(e)};
    int widest = 0;
    for (int k = 0; k < P; ++k) {
      const double s2 = var[k] / n;
      m_mu[id * m_PP + k] = float(mean[k]);
      m_a[id * m_PP + k] = float(1 / (m_H + 2 * s2));
      m_s2[id * m_PP + k] = float(s2);
      nd.log_norm -= 0.5 * std::log1p(2 * s2 / m_H);
      if (hi[k] - lo[k] > hi[widest] - lo[widest]) widest = k;
    }
    if (e - b > leaf_size && hi[widest] > lo[widest]) {
      const std::size_t mid = b + (e - b) / 2;
      std::nth_element(m_order.begin() + b, m_order.begin() + mid, m_order.begin() + e, [&](std::uint32_t u, std::uint32_t v) {
        const float yu = Y[std::size_t(u) * P + widest], yv = Y[std::size_t(v) * P + widest];
        return yu < yv || (yu == yv && u < v);
      });
      nd.first_leaf = std::uint32_t(m_leaf_begin.size());
      nd.left = build(Y, b, mid);
      nd.right = build(Y, mid, e);
      nd.last_leaf = std::uint32_t(m_leaf_begin.size());
    } else {
      nd.first_leaf = std::uint32_t(m_leaf_begin.size());
      m_leaf_begin.push_back(std::uint32_t(b));
      m_leaf_node.push_back(std::uint32_t(id));
      nd.last_leaf = nd.first_leaf + 1;
    }
    m_nodes[id] = nd;
    return id;
  }

  // q in the principal axes, padded (thread-local storage).
  const float* rotated_query(const float* q) const
  {
    thread_local Eigen::VectorXf y;
    y.setZero(m_PP);
    y.head(m.P) = m_R.transpose() * Eigen::Map<const Eigen::VectorXf>(q, m.P);
    return y.data();
  }
  // The leaf of `sample`, or of the sample nearest to c: the block whose plan a single query
  // at c shares.
  std::size_t leaf_of(const Vector3& c, std::size_t sample) const
  {
    const std::uint32_t t = m_position[sample != no_sample ? sample : std::size_t(m.samples->nearest(c).first)];
    return std::size_t(std::upper_bound(m_leaf_begin.begin(), m_leaf_begin.end(), t) - m_leaf_begin.begin()) - 1;
  }
  void block_centres(std::size_t b, const Vector3* centres, std::vector<Vector3>& c) const
  {
    c.clear();
    for (std::uint32_t t = m_leaf_begin[b]; t < m_leaf_begin[b + 1]; ++t) c.push_back(centres[m_order[t]]);
  }

  // The plan for queries modelled by the Gaussian of mean y (principal axes, padded) and
  // per-coordinate variance s2 (null: one query), against the nodes' models (the expectation
  // of the weight between two Gaussians: their variances add). From the root, the node of
  // largest modelled weight is split, at most max_refinements times; the heaviest leaves are
  // summed exactly, the nodes over which the log-weight hardly varies are taken whole, the
  // others are sampled in proportion to their modelled weights.
  void make_plan(const float* y, const float* yr, const float* s2, std::uint64_t seed, Plan& plan) const
  {
    const int PP = m_PP;
    thread_local std::vector<std::pair<std::uint32_t, double>> frontier, modelled;  // node, weight per member
    thread_local Eigen::ArrayXf a, s;
    using Map = Eigen::Map<const Eigen::ArrayXf>;
    const Map yq(y, PP);
    auto model_weight = [&](std::size_t id) {
      const Map mu(&m_mu[id * PP], PP);
      double log_norm = m_nodes[id].log_norm;
      if (s2) {
        s = Map(&m_s2[id * PP], PP) + Map(s2, PP);
        a = 1 / (m_H + 2 * s);
        log_norm = -0.5 * (2 * s / float(m_H)).log1p().sum();
      } else {
        a = Map(&m_a[id * PP], PP);
      }
      float e1 = (a * (yq - mu).square()).sum();
      if (yr) e1 = (std::min)(e1, (a * (Map(yr, PP) - mu).square()).sum());
      const double ex = double(e1) - log_norm;
      return ex < 40 ? std::exp(-ex) : 0.0;
    };
    // The variance of the log-weight -||y - q||^2 / H over the node's members for the queries
    // (the closer rotation): sum_k (4 ((q_k - mu_k)^2 + s2_k) s_k^2 + 2 s_k^4) / H^2.
    auto log_weight_variance = [&](std::size_t id) {
      const Map mu(&m_mu[id * PP], PP), sn(&m_s2[id * PP], PP);
      const bool rotated = yr && (Map(yr, PP) - mu).square().sum() < (yq - mu).square().sum();
      const Map z(rotated ? yr : y, PP);
      const float v = s2 ? (4 * ((z - mu).square() + Map(s2, PP)) * sn + 2 * sn.square()).sum()
                         : (4 * (z - mu).square() * sn + 2 * sn.square()).sum();
      return double(v) / (m_H * m_H);
    };
    auto mass = [&](const std::pair<std::uint32_t, double>& x) { return x.second * m_nodes[x.first].size(); };
    auto lighter = [&](const std::pair<std::uint32_t, double>& x, const std::pair<std::uint32_t, double>& z) {
      return mass(x) < mass(z) || (mass(x) == mass(z) && x.first > z.first);
    };
    modelled.clear();
    frontier.clear();
    auto push = [&](std::uint32_t id) {
      const double w = model_weight(id);
      if (!(w > 0)) return;
      frontier.emplace_back(id, w);
      std::push_heap(frontier.begin(), frontier.end(), lighter);
    };
    push(0);
    for (std::size_t split = 0; split < max_refinements && !frontier.empty();) {
      std::pop_heap(frontier.begin(), frontier.end(), lighter);
      const auto x = frontier.back();
      frontier.pop_back();
      const Node& nd = m_nodes[x.first];
      if (nd.left < 0) { modelled.push_back(x); continue; }
      push(std::uint32_t(nd.left));
      push(std::uint32_t(nd.right));
      ++split;
    }
    modelled.insert(modelled.end(), frontier.begin(), frontier.end());
    double total = 0;
    for (const auto& x : modelled) total += mass(x);
    std::sort(modelled.begin(), modelled.end(), [&](const auto& x, const auto& z) {
      return mass(x) > mass(z) || (mass(x) == mass(z) && x.first < z.first);
    });
    // The heaviest leaves, exactly.
    plan.ranges.clear();
    plan.whole.clear();
    double covered = 0;
    std::size_t members = 0, n_exact = 0;
    for (std::size_t h = 0; h < modelled.size() && covered < exact_share * total; ++h) {
      const Node& nd = m_nodes[modelled[h].first];
      if (nd.left >= 0) continue;  // only leaves are summed exactly
      if (members + (nd.end - nd.begin) > max_exact_members) break;
      members += nd.end - nd.begin;
      covered += mass(modelled[h]);
      plan.ranges.push_back({nd.begin, nd.end, 0, 1.f});
      std::swap(modelled[n_exact++], modelled[h]);
    }
    // The other nodes: whole where the weight hardly varies over their members (where all
    // patches are alike, a sample would only add noise), else sampled.
    double rest = 0;
    std::size_t n_sampled = n_exact;
    for (std::size_t h = n_exact; h < modelled.size(); ++h) {
      if (log_weight_variance(modelled[h].first) < max_log_weight_spread * max_log_weight_spread) {
        plan.whole.push_back(modelled[h].first);
      } else {
        rest += mass(modelled[h]);
        modelled[n_sampled++] = modelled[h];
      }
    }
    std::sort(plan.whole.begin(), plan.whole.end(), [&](std::uint32_t u, std::uint32_t v) { return m_nodes[u].begin < m_nodes[v].begin; });
    const std::size_t offset = std::size_t(seed >> 1);
    for (std::size_t h = n_exact; h < n_sampled; ++h) {
      const Node& nd = m_nodes[modelled[h].first];
      // Samples in proportion to the estimated weight, at least one: the first members of its
      // leaves (random within a leaf), of every leaf or of every stride-th one, from a start
      // that depends on the block (cyclically), so that the errors of the blocks are independent.
      const double k = std::ceil(double(sampled_members) * mass(modelled[h]) / (std::max)(rest, 1e-300));
      const std::size_t L = nd.last_leaf - nd.first_leaf;
      const std::size_t per_leaf = std::size_t(std::ceil((std::max)(k, 1.0) / double(L)));
      const std::size_t leaf_stride = per_leaf > 1 ? 1 : (std::max<std::size_t>)(1, std::size_t(double(L) / (std::max)(k, 1.0)));
      for (std::size_t l = nd.first_leaf + (leaf_stride > 1 ? offset % leaf_stride : 0); l < nd.last_leaf; l += leaf_stride) {
        const std::uint32_t b = m_leaf_begin[l], n_leaf = m_leaf_begin[l + 1] - b;
        const std::uint32_t j = std::uint32_t((std::min<std::size_t>)(per_leaf, n_leaf));
        const float factor = float(double(n_leaf) / double(j) * double(leaf_stride));
        const std::uint32_t start = std::uint32_t((offset / 7 + l * 2654435761u) % n_leaf), stop = start + j;
        plan.ranges.push_back({b + start, b + (std::min)(stop, n_leaf), 0, factor});
        if (stop > n_leaf) plan.ranges.push_back({b, b + (stop - n_leaf), 0, factor});
      }
    }
    std::sort(plan.ranges.begin(), plan.ranges.end(), [](const auto& u, const auto& v) { return u.begin < v.begin; });
    plan.candidates = 0;
    for (auto& r : plan.ranges) { r.offset = plan.candidates; plan.candidates += r.end - r.begin; }
  }

  // The queries Y (n rows of m_PP floats in the principal axes) at base points c, with the
  // plan of leaf `block`.
  // Writes their sums to sums[a], or their mean descriptors (original axes) to
  // out[k * stride + a] (out[k * stride + rows[a]] if rows is given).
  void run(const float* Y, std::size_t n, const Vector3* c, std::size_t block, Weighted_sum* sums, float* out,
           std::size_t stride, const std::uint32_t* rows = nullptr) const
  {
    const int P = m.P, PP = m_PP;
    using Matrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    const Eigen::Map<const Matrix> Q(Y, Eigen::Index(n), PP);
    thread_local Matrix Qr, C, D, Dr;
    thread_local Eigen::VectorXf mean, mean_r;
    thread_local Plan plan;
    if (m.rotations) {  // the reversed grids, in the principal axes
      Qr.resize(Eigen::Index(n), PP);
      Qr.setZero();
      Qr.leftCols(P) = (Q.leftCols(P) * m_R.transpose()).rowwise().reverse() * m_R;
    }
    // The plan of the leaf, from its Gaussian (its members' mean and variance): the same for a
    // sample's query in its block and alone (an evaluation at the sample).
    const std::size_t leaf = m_leaf_node[block];
    mean = Eigen::Map<const Eigen::VectorXf>(&m_mu[leaf * PP], PP);
    if (m.rotations) {
      mean_r.setZero(PP);
      mean_r.head(P) = m_R.transpose() * (m_R * mean.head(P)).reverse();
    }
    make_plan(mean.data(), m.rotations ? mean_r.data() : nullptr, &m_s2[leaf * PP], splitmix64(block), plan);
    // The candidates' rows, centred on the queries' mean (less cancellation in the distances).
    const Eigen::Index M = plan.candidates;
    C.resize(M, PP);
    thread_local std::vector<float> factor;
    thread_local std::vector<double> value, px, py, pz;  // the candidates' values and positions
    const bool exclusion = m.exclusion > 0;
    factor.resize(M);
    if (sums) value.resize(M);
    if (exclusion) { px.resize(M); py.resize(M); pz.resize(M); }
    for (const auto& r : plan.ranges)
      for (std::uint32_t t = r.begin; t < r.end; ++t) {
        const Eigen::Index j = r.offset + (t - r.begin);
        C.row(j) = Eigen::Map<const Eigen::RowVectorXf>(&m_rows[std::size_t(t) * PP], PP) - mean.transpose();
        factor[j] = r.factor;
        if (sums) value[j] = m_tree_values[t];
        if (exclusion) { px[j] = m_tree_x[t]; py[j] = m_tree_y[t]; pz[j] = m_tree_z[t]; }
      }
    // ||q - y||^2 = |q|^2 + |y|^2 - 2 q.y as a matrix product: each row read once per block.
    const Eigen::VectorXf cn = C.rowwise().squaredNorm();
    auto distances = [&](const auto& Qm, Matrix& out_d) {
      const Matrix Qc = Qm.rowwise() - mean.transpose();
      out_d.noalias() = -2 * Qc * C.transpose();
      out_d.colwise() += Qc.rowwise().squaredNorm();
      out_d.rowwise() += cn.transpose();
    };
    distances(Q, D);
    if (m.rotations) { distances(Qr, Dr); D = D.cwiseMin(Dr); }
    const float scale = float(1 / m_H);
    D = (-(D.array().max(0.f) * scale)).exp().matrix();  // eq. (9)
    D = (D.array() > negligible_weight).select(D.array(), 0.f).matrix();
    D.array().rowwise() *= Eigen::Map<const Eigen::ArrayXf>(factor.data(), M).transpose();
    // The exclusion balls: no weight for the samples around each query's base point. The
    // candidates by their distances to it, all of them (a vectorised pass over the block's
    // candidates: at 413k samples, walking the grid of cubes for them was 11.6 % of the
    // construction); the members of the nodes taken whole, rare, from the grid of cubes: the
    // state of every leaf (-1 not whole, h >= 0 in the whole node plan.whole[h]) sorts a ball's
    // samples with one look-up in a small array, all -1 between calls.
    thread_local std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> excluded;
    excluded.resize(n);
    for (std::size_t a = 0; a < n; ++a) excluded[a].clear();
    if (exclusion && M > 0) {
      const double ex2 = m.exclusion * m.exclusion;
      const double* X = px.data();
      const double* Yp = py.data();
      const double* Z = pz.data();
      for (std::size_t a = 0; a < n; ++a) {
        const double cx = c[a].x(), cy = c[a].y(), cz = c[a].z();
        float* row = &D(Eigen::Index(a), 0);
        for (Eigen::Index j = 0; j < M; ++j) {
          const double dx = X[j] - cx, dy = Yp[j] - cy, dz = Z[j] - cz;
          row[j] = dx * dx + dy * dy + dz * dz < ex2 ? 0.f : row[j];
        }
      }
    }
    if (exclusion && !plan.whole.empty()) {
      thread_local std::vector<std::int32_t> leaf_state;
      if (leaf_state.size() != m_leaf_node.size()) leaf_state.assign(m_leaf_node.size(), -1);
      auto mark = [&](bool set) {
        for (std::size_t h = 0; h < plan.whole.size(); ++h) {
          const Node& nd = m_nodes[plan.whole[h]];
          std::fill(leaf_state.begin() + nd.first_leaf, leaf_state.begin() + nd.last_leaf, set ? std::int32_t(h) : -1);
        }
      };
      mark(true);
      const std::int32_t* states = leaf_state.data();
      const Exclusion_entry* entry = m_exclusion_entry.data();
      for (std::size_t a = 0; a < n; ++a) {
        auto& ex = excluded[a];
        m.exclusion_grid->for_each_entry_within(c[a], [&](std::uint32_t e) {
          const std::int32_t state = states[entry[e].leaf];
          if (state >= 0) ex.emplace_back(entry[e].position, std::uint32_t(state));
        });
      }
      mark(false);
    }
    // The nodes taken whole, for each query by its own modelled weight, minus their members in
    // its exclusion ball.
    thread_local std::vector<double> wn;
    auto whole_weights = [&](std::size_t a) {
      wn.clear();
      using Map = Eigen::Map<const Eigen::ArrayXf>;
      for (const std::uint32_t id : plan.whole) {
        const Map mu(&m_mu[id * PP], PP), aa(&m_a[id * PP], PP);
        float e1 = (aa * (Q.row(Eigen::Index(a)).transpose().array() - mu).square()).sum();
        if (m.rotations) e1 = (std::min)(e1, (aa * (Qr.row(Eigen::Index(a)).transpose().array() - mu).square()).sum());
        const double ex = double(e1) - m_nodes[id].log_norm;
        wn.push_back(ex < 40 ? std::exp(-ex) : 0.0);
      }
    };
    if (sums) {
      // Branch-free, vectorised reductions in double (a test for w > 0 per candidate cost as
      // much as the distances).
      thread_local Eigen::ArrayXd wd;
      const Eigen::Map<const Eigen::ArrayXd> v(value.data(), M);
      for (std::size_t a = 0; a < n; ++a) {
        wd = D.row(Eigen::Index(a)).transpose().array().cast<double>();
        Weighted_sum s;
        s.weight = wd.sum();
        s.weighted = (wd * v).sum();
        s.weight2 = wd.square().sum();
        whole_weights(a);
        for (std::size_t h = 0; h < plan.whole.size(); ++h) s.add_group(wn[h], m_nodes[plan.whole[h]].size(), m_value_sum[plan.whole[h]]);
        for (const auto& [t, h] : excluded[a]) s.add(-wn[h], m_tree_values[t]);
        sums[a] = s;
      }
      return;
    }
    Matrix acc = D * C;  // sum_j w_j (y_j - mean)
    Eigen::VectorXd sw = D.cast<double>().rowwise().sum();
    for (std::size_t a = 0; a < n; ++a) {
      Eigen::VectorXd accd = acc.row(Eigen::Index(a)).transpose().cast<double>() + sw[Eigen::Index(a)] * mean.cast<double>();
      whole_weights(a);
      for (std::size_t h = 0; h < plan.whole.size(); ++h) {
        const double w = wn[h] * m_nodes[plan.whole[h]].size();
        sw[Eigen::Index(a)] += w;
        accd += w * Eigen::Map<const Eigen::VectorXf>(&m_mu[std::size_t(plan.whole[h]) * PP], PP).cast<double>();
      }
      for (const auto& [t, h] : excluded[a]) {
        sw[Eigen::Index(a)] -= wn[h];
        accd -= wn[h] * Eigen::Map<const Eigen::VectorXf>(&m_rows[std::size_t(t) * PP], PP).cast<double>();
      }
      const std::size_t col = rows ? rows[a] : a;
      Eigen::VectorXf o(P);
      if (!(sw[Eigen::Index(a)] > 0)) o = m_R * Q.row(Eigen::Index(a)).head(P).transpose();  // no weight: the query
      else o = m_R * (accd.head(P) / sw[Eigen::Index(a)]).cast<float>();  // back from the principal axes
      for (int k = 0; k < P; ++k) out[std::size_t(k) * stride + col] = o[k];
    }
  }

  static constexpr float negligible_weight = 4.2e-18f;  // exp(-40)
  static constexpr double max_log_weight_spread = 0.1;

  double m_H;                           // h^2 (2n+1)^2
  int m_PP = 0;                         // the padded row length
  Eigen::MatrixXf m_R;                  // the principal axes (columns)
  std::vector<std::uint32_t> m_order;   // the samples in tree order
  std::vector<float> m_rows;            // the rotated descriptors in tree order, row-major, padded
  std::vector<std::uint32_t> m_leaf_begin;  // the first position of every leaf, and N
  std::vector<std::uint32_t> m_leaf_node;   // the node of every leaf
  std::vector<Node> m_nodes;
  std::vector<float> m_mu, m_a, m_s2;   // per node: mean, 1 / (H + 2 s_k^2), s_k^2 (padded, 0)
  std::vector<double> m_value_sum;      // per node: the sum of its members' values
  std::vector<std::uint32_t> m_position;  // the position in tree order of every sample
  struct Exclusion_entry { std::uint32_t leaf, position; };
  std::vector<Exclusion_entry> m_exclusion_entry;  // per entry of the exclusion grid
  std::vector<double> m_tree_values;      // the values in tree order
  std::vector<double> m_tree_x, m_tree_y, m_tree_z;  // the samples' positions in tree order (with an exclusion ball)
};

// The sum that `prm` selects, over `d`.
inline std::unique_ptr<Non_local_sum> make_non_local_sum(const Sum_data& d, const Parameters& prm)
{
  switch (prm.sum_policy()) {
  case Sum::exact: return std::make_unique<Exact_sum>(d);
  case Sum::indexed: return std::make_unique<Indexed_sum>(d, prm);
  case Sum::clustered: return std::make_unique<Clustered_sum>(d);
  }
  return std::make_unique<Indexed_sum>(d, prm);
}

} // namespace internal
} // namespace NLPSS
} // namespace CGAL

#endif
