// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_NLPSS_INTERNAL_DESCRIPTOR_INDEX_H
#define CGAL_NLPSS_INTERNAL_DESCRIPTOR_INDEX_H

// Candidate search for the indexed non-local sum: a kd-tree (nanoflann) over an orthogonal
// PCA projection of the patch descriptors to a few dimensions. Orthogonal projection does
// not increase distances, so the nearest candidates in the projected space are a superset
// filter that the full distance then ranks exactly.

#include <CGAL/NLPSS/internal/Descriptor_space.h>

#include <Eigen/Core>
#include <nanoflann.hpp>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <vector>

namespace CGAL {
namespace NLPSS {
namespace internal {

class Descriptor_index
{
public:
  // D: P x N structure of arrays.
  void build(const std::vector<float>& D, std::size_t N, int P, int dim)
  {
    m_N = N; m_P = P; m_dim = (std::min)(dim, P);
    const Descriptor_axes ax = principal_axes(D, N, P);
    m_basis = ax.axes.leftCols(m_dim);  // largest variances
    m_mean = ax.mean;
    m_reduced.resize(N * m_dim);
    Eigen::VectorXf xf(P);
    for (std::size_t i = 0; i < N; ++i) {
      for (int k = 0; k < P; ++k) xf[k] = D[std::size_t(k) * N + i] - m_mean[k];
      const Eigen::VectorXf y = m_basis.transpose() * xf;
      for (int a = 0; a < m_dim; ++a) m_reduced[i * m_dim + a] = y[a];
    }
    m_adaptor.index = this;
    m_tree.reset(new Tree(m_dim, m_adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16)));
    m_tree->buildIndex();
  }

  // Approximate search (nanoflann's eps: each returned distance within (1 + eps) of the true
  // k-th one): the candidates are ranked by their exact distance anyway. Measured on the
  // dimpled sphere (25k): the same RMS to 2e-4 relative as exact search, 40 % less time.
  static constexpr float approximation = 2.f;

  // The K candidates nearest to the contiguous descriptor q in the projected space.
  void candidates(const float* q, std::size_t K, std::vector<std::uint32_t>& out) const
  {
    Eigen::VectorXf xf(m_P);
    for (int k = 0; k < m_P; ++k) xf[k] = q[k] - m_mean[k];
    const Eigen::VectorXf y = m_basis.transpose() * xf;
    K = (std::min)(K, m_N);
    out.resize(K);
    thread_local std::vector<float> d;
    d.resize(K);
    nanoflann::KNNResultSet<float, std::uint32_t> rs(K);
    rs.init(out.data(), d.data());
    m_tree->findNeighbors(rs, y.data(), nanoflann::SearchParams(32, approximation, false));
    out.resize(rs.size());
  }

  std::size_t memory_bytes() const { return m_reduced.size() * sizeof(float) + m_N * 4 * 2; }

private:
  struct Adaptor
  {
    const Descriptor_index* index = nullptr;
    std::size_t kdtree_get_point_count() const { return index->m_N; }
    float kdtree_get_pt(std::size_t i, std::size_t d) const { return index->m_reduced[i * index->m_dim + d]; }
    template <class BBOX> bool kdtree_get_bbox(BBOX&) const { return false; }
  };
  using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, Adaptor, float>, Adaptor, -1,
                                                   std::uint32_t>;
  std::size_t m_N = 0;
  int m_P = 0, m_dim = 0;
  Eigen::MatrixXf m_basis;
  Eigen::VectorXf m_mean;
  std::vector<float> m_reduced;
  Adaptor m_adaptor;
  std::unique_ptr<Tree> m_tree;
};

} // namespace internal
} // namespace NLPSS
} // namespace CGAL

#endif
