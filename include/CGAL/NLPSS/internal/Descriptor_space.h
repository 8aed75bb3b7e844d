// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_NLPSS_INTERNAL_DESCRIPTOR_SPACE_H
#define CGAL_NLPSS_INTERNAL_DESCRIPTOR_SPACE_H

// What the non-local sums share about the space of patch descriptors: its principal axes and
// the patch distance of eq. (8) (times (2n+1)^2) with the optional 180-degree rotation.

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cstddef>
#include <vector>

namespace CGAL {
namespace NLPSS {
namespace internal {

// The mean and the principal axes (columns, largest variance first) of the descriptors
// D (P x N, structure of arrays), from a deterministic subsample of about 20 000.
struct Descriptor_axes
{
  Eigen::VectorXf mean;
  Eigen::MatrixXf axes;
};

inline Descriptor_axes principal_axes(const std::vector<float>& D, std::size_t N, int P)
{
  const std::size_t stride = (std::max<std::size_t>)(1, N / 20000);
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(P), x(P);
  std::size_t count = 0;
  for (std::size_t i = 0; i < N; i += stride, ++count)
    for (int k = 0; k < P; ++k) mean[k] += D[std::size_t(k) * N + i];
  mean /= double((std::max<std::size_t>)(count, 1));
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(P, P);
  for (std::size_t i = 0; i < N; i += stride) {
    for (int k = 0; k < P; ++k) x[k] = D[std::size_t(k) * N + i] - mean[k];
    C.noalias() += x * x.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(C);
  return Descriptor_axes{mean.cast<float>(), eig.eigenvectors().rowwise().reverse().cast<float>()};
}

// Rows of descriptors padded with zeros to a multiple of 8 floats, so that the distances run
// on whole SIMD packets.
inline int padded_size(int P) { return (P + 7) / 8 * 8; }

// ||r - q||^2, or min(||r - q||^2, ||r - q_rotated||^2) when q_rotated is given (patches
// compared also rotated by 180 degrees), over n floats, n a multiple of 8. Eight independent
// partial sums: a loop the compiler vectorises without reassociating (no -ffast-math needed).
inline float squared_distance(const float* r, const float* q, const float* q_rotated, int n)
{
  float a[8] = {0, 0, 0, 0, 0, 0, 0, 0}, b[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  for (int k = 0; k < n; k += 8)
    for (int l = 0; l < 8; ++l) { const float e = r[k + l] - q[k + l]; a[l] += e * e; }
  const float d2 = ((a[0] + a[4]) + (a[1] + a[5])) + ((a[2] + a[6]) + (a[3] + a[7]));
  if (!q_rotated) return d2;
  for (int k = 0; k < n; k += 8)
    for (int l = 0; l < 8; ++l) { const float e = r[k + l] - q_rotated[k + l]; b[l] += e * e; }
  return (std::min)(d2, ((b[0] + b[4]) + (b[1] + b[5])) + ((b[2] + b[6]) + (b[3] + b[7])));
}

} // namespace internal
} // namespace NLPSS
} // namespace CGAL

#endif
