// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_NLPSS_INTERNAL_FIXED_RADIUS_GRID_H
#define CGAL_NLPSS_INTERNAL_FIXED_RADIUS_GRID_H

// The samples strictly closer than one fixed radius r to a point, from a grid of cubes of side
// r: the samples of at most 3 x 3 x 3 cubes, stored cube by cube with their coordinates
// contiguous. The non-local sums ask this for every query's exclusion ball (hundreds of
// samples); at 100k samples the kd-tree took 14 us per ball, a fifth of the sums' time.
// Cells are sorted 64-bit keys (no dense array: an outlier far away costs nothing); the cell
// coordinates are clamped to 20 bits, which merges far cells but never loses a sample.

#include <CGAL/PSS_sample_set_3.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

namespace CGAL {
namespace NLPSS {
namespace internal {

class Fixed_radius_grid
{
public:
  Fixed_radius_grid() = default;
  Fixed_radius_grid(const PSS_sample_set_3& S, double radius) : Fixed_radius_grid(S.points(), S.bbox_min(), radius) {}

  /// Over any points; `min` is a corner below most of them (those below it share the first
  /// cubes: slower, never wrong). A point with a NaN coordinate is never found.
  Fixed_radius_grid(const std::vector<Vector3>& points, const Vector3& min, double radius)
    : m_r(radius), m_inv(1 / radius), m_min(min)
  {
    const std::size_t N = points.size();
    std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(N);
    for (std::size_t i = 0; i < N; ++i) {
      const Vector3& p = points[i];
      keyed[i] = {key(cell(p.x(), 0), cell(p.y(), 1), cell(p.z(), 2)), std::uint32_t(i)};
    }
    std::sort(keyed.begin(), keyed.end());
    m_x.resize(N); m_y.resize(N); m_z.resize(N); m_id.resize(N);
    for (std::size_t e = 0; e < N; ++e) {
      const std::uint32_t i = keyed[e].second;
      m_x[e] = points[i].x(); m_y[e] = points[i].y(); m_z[e] = points[i].z(); m_id[e] = i;
      if (e == 0 || keyed[e].first != keyed[e - 1].first) { m_keys.push_back(keyed[e].first); m_begin.push_back(std::uint32_t(e)); }
    }
    m_begin.push_back(std::uint32_t(N));
  }

  /// The grid's entries (one per sample, cube by cube) and the sample of entry e: per-sample
  /// data stored by entry is read in the order the searches visit it.
  std::size_t entries() const { return m_id.size(); }
  std::uint32_t sample(std::uint32_t e) const { return m_id[e]; }
  /// The position of entry e.
  Vector3 position(std::uint32_t e) const { return Vector3(m_x[e], m_y[e], m_z[e]); }
  /// The radius r.
  double radius() const { return m_r; }

  /// Calls f(e) for every entry e whose sample lies strictly within r of c.
  template <class F>
  void for_each_entry_within(const Vector3& c, F&& f) const
  {
    if (m_keys.empty()) return;
    const double r2 = m_r * m_r;
    std::uint64_t lo[3], hi[3];
    for (int a = 0; a < 3; ++a) { lo[a] = cell(c[a] - m_r, a); hi[a] = cell(c[a] + m_r, a); }
    for (std::uint64_t x = lo[0]; x <= hi[0]; ++x)
      for (std::uint64_t y = lo[1]; y <= hi[1]; ++y) {
        // The cubes (x, y, lo[2] .. hi[2]) are contiguous in key order.
        const std::uint64_t k1 = key(x, y, hi[2]);
        std::size_t k = std::size_t(std::lower_bound(m_keys.begin(), m_keys.end(), key(x, y, lo[2])) - m_keys.begin());
        if (k == m_keys.size() || m_keys[k] > k1) continue;
        std::size_t k_end = k;
        while (k_end < m_keys.size() && m_keys[k_end] <= k1) ++k_end;
        for (std::uint32_t e = m_begin[k]; e < m_begin[k_end]; ++e) {
          const double dx = m_x[e] - c.x(), dy = m_y[e] - c.y(), dz = m_z[e] - c.z();
          if (dx * dx + dy * dy + dz * dz < r2) f(e);
        }
      }
  }

private:
  static constexpr std::uint64_t max_cell = (std::uint64_t(1) << 20) - 1;
  // Monotone in v (the floor of a monotone rounding, clamped): a sample within r of c lies in
  // a cube between cell(c - r) and cell(c + r) along every axis.
  std::uint64_t cell(double v, int axis) const
  {
    const double t = std::floor((v - m_min[axis]) * m_inv);
    if (!(t > 0)) return 0;  // also NaN
    return t >= double(max_cell) ? max_cell : std::uint64_t(t);
  }
  static std::uint64_t key(std::uint64_t x, std::uint64_t y, std::uint64_t z) { return (x << 40) | (y << 20) | z; }

  double m_r = 0, m_inv = 0;
  Vector3 m_min = Vector3::Zero();
  std::vector<std::uint64_t> m_keys;   // the non-empty cubes, sorted
  std::vector<std::uint32_t> m_begin;  // the first entry of every cube, and N
  std::vector<double> m_x, m_y, m_z;   // the samples cube by cube
  std::vector<std::uint32_t> m_id;     // their indices
};

} // namespace internal
} // namespace NLPSS
} // namespace CGAL

#endif
