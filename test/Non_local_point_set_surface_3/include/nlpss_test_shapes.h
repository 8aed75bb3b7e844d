// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Ground-truth shapes for tests, benchmarks and the demo: dense triangle meshes of analytic
// or procedural surfaces (some carrying a regular, repeated relief), sampled with seeded
// Gaussian noise, and the exact distance to the true surface through a CGAL AABB tree.
#ifndef NLPSS_TEST_SHAPES_H
#define NLPSS_TEST_SHAPES_H

#include <CGAL/Simple_cartesian.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/jet_estimate_normals.h>
#include <CGAL/property_map.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <functional>
#include <sstream>
#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace nlpss_test {

using K = CGAL::Simple_cartesian<double>;
using Point = K::Point_3;
using Vector = K::Vector_3;
using Point_with_normal = std::pair<Point, Vector>;
using Point_list = std::vector<Point_with_normal>;

struct Mesh
{
  std::string name;
  std::vector<Point> vertices;
  std::vector<std::array<std::uint32_t, 3>> faces;
};

// Deterministic across standard libraries (std::normal_distribution is not).
struct Rng
{
  std::mt19937_64 g;
  explicit Rng(std::uint64_t seed) : g(seed) {}
  double uniform() { return (g() >> 11) * (1.0 / 9007199254740992.0); }
  double gaussian()
  {
    double u1 = uniform();
    while (u1 <= 1e-300) u1 = uniform();
    const double u2 = uniform();
    return std::sqrt(-2 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }
};

// ---- meshes --------------------------------------------------------------------------
// Icosphere with every vertex moved to radius(direction).
inline Mesh radial_mesh(const std::string& name, int level, const std::function<double(const Vector&)>& radius)
{
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<Vector> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                           {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& x : v) x = x / std::sqrt(x.squared_length());
  std::vector<std::array<std::uint32_t, 3>> f = {
      {0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
      {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
    auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      auto key = std::make_pair((std::min)(a, b), (std::max)(a, b));
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      Vector m = v[a] + v[b];
      v.push_back(m / std::sqrt(m.squared_length()));
      return mid[key] = std::uint32_t(v.size() - 1);
    };
    std::vector<std::array<std::uint32_t, 3>> g;
    g.reserve(f.size() * 4);
    for (const auto& tr : f) {
      const std::uint32_t a = midpoint(tr[0], tr[1]), b = midpoint(tr[1], tr[2]), c = midpoint(tr[2], tr[0]);
      g.push_back({tr[0], a, c}); g.push_back({tr[1], b, a}); g.push_back({tr[2], c, b}); g.push_back({a, b, c});
    }
    f.swap(g);
  }
  Mesh m;
  m.name = name;
  for (const auto& d : v) { const double r = radius(d); m.vertices.push_back(CGAL::ORIGIN + r * d); }
  m.faces = f;
  return m;
}

// Parametric torus, minor radius r(u, v) (u around the axis, v around the tube).
inline Mesh torus_mesh(const std::string& name, int nu, int nv, double R, const std::function<double(double, double)>& r)
{
  Mesh m;
  m.name = name;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * M_PI * i / nu, v = 2 * M_PI * j / nv, rr = r(u, v);
      m.vertices.emplace_back((R + rr * std::cos(v)) * std::cos(u), (R + rr * std::cos(v)) * std::sin(u), rr * std::sin(v));
    }
  auto id = [&](int i, int j) { return std::uint32_t(((i + nu) % nu) * nv + (j + nv) % nv); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      m.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

// Height field z = h(x, y) over [-1, 1]^2 (an open surface with a border).
inline Mesh height_field_mesh(const std::string& name, int n, const std::function<double(double, double)>& h)
{
  Mesh m;
  m.name = name;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      const double x = -1 + 2.0 * i / n, y = -1 + 2.0 * j / n;
      m.vertices.emplace_back(x, y, h(x, y));
    }
  auto id = [&](int i, int j) { return std::uint32_t(i * (n + 1) + j); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      m.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

// Fibonacci lattice directions: centres of the repeated bumps.
inline std::vector<Vector> fibonacci_directions(int n)
{
  std::vector<Vector> d;
  const double ga = M_PI * (3 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1 - 2 * (i + 0.5) / n, r = std::sqrt(1 - z * z);
    d.emplace_back(r * std::cos(ga * i), r * std::sin(ga * i), z);
  }
  return d;
}

// A radial relief made of identical bumps (amplitude > 0) or dimples (< 0).
inline std::function<double(const Vector&)> bump_field(int count, double amplitude, double width)
{
  auto centres = std::make_shared<std::vector<Vector>>(fibonacci_directions(count));
  return [=](const Vector& d) {
    double r = 1;
    for (const auto& c : *centres) {
      const double cosang = (std::max)(-1.0, (std::min)(1.0, d * c));
      const double a = std::acos(cosang);
      if (a < 3 * width) r += amplitude * std::exp(-0.5 * (a / width) * (a / width));
    }
    return r;
  };
}

// A building facade: a flat wall (z = 0) with a grid of identical recessed arched windows
// with sharp edges (an open surface). The numbers were fixed before any measurement on it:
// windows 1 wide, a 1 x 1 rectangle under a semicircular arch of radius 0.5 (opening 1.5
// high, the arch a 32-gon), recessed 0.2 (vertical side walls, flat back); 16 columns x 12
// rows at a pitch of 2 x 2.5, wall 32 x 30. Area 1135.5, so at 100 000 samples the average
// spacing is about 0.09: windows about 11 spacings wide, recessed about 2.2.
inline Mesh facade_mesh()
{
  const int columns = 16, rows = 12, arch_segments = 32;
  const double pitch_x = 2.0, pitch_y = 2.5, half_width = 0.5, depth = 0.2;
  // Window outline, counter-clockwise about the cell centre (0, 0): bottom edge, right side,
  // arch (centre (0, 0.25)), left side; straight parts subdivided for less slender triangles.
  std::vector<std::array<double, 2>> outline;
  for (int k = 0; k < 4; ++k) outline.push_back({-half_width + 0.25 * k, -0.75});
  for (int k = 0; k < 4; ++k) outline.push_back({half_width, -0.75 + 0.25 * k});
  for (int k = 0; k < arch_segments; ++k) {
    const double a = M_PI * k / arch_segments;
    outline.push_back({half_width * std::cos(a), 0.25 + half_width * std::sin(a)});
  }
  for (int k = 0; k < 4; ++k) outline.push_back({-half_width, 0.25 - 0.25 * k});
  const std::size_t m = outline.size();
  // Where the ray from the centre through q leaves the cell [-1, 1] x [-1.25, 1.25].
  auto on_border = [&](const std::array<double, 2>& q) {
    const double s = (std::min)(q[0] != 0 ? 0.5 * pitch_x / std::abs(q[0]) : 1e300,
                                q[1] != 0 ? 0.5 * pitch_y / std::abs(q[1]) : 1e300);
    return std::array<double, 2>{s * q[0], s * q[1]};
  };
  // The cell corner between the border points a and b (counter-clockwise), if they lie on
  // different sides.
  auto corner_between = [&](const std::array<double, 2>& a, const std::array<double, 2>& b, std::array<double, 2>& c) {
    const double X = 0.5 * pitch_x, Y = 0.5 * pitch_y;
    auto side = [&](const std::array<double, 2>& p) {  // 0 right, 1 top, 2 left, 3 bottom
      if (std::abs(p[0] - X) < 1e-12 && p[1] > -Y + 1e-12) return 0;
      if (std::abs(p[1] - Y) < 1e-12 && p[0] < X - 1e-12) return 1;
      if (std::abs(p[0] + X) < 1e-12 && p[1] < Y - 1e-12) return 2;
      return 3;
    };
    const int sa = side(a), sb = side(b);
    if (sa == sb) return false;
    const std::array<std::array<double, 2>, 4> corners = {{{X, Y}, {-X, Y}, {-X, -Y}, {X, -Y}}};
    c = corners[sa];  // the corner that ends side sa counter-clockwise
    return true;
  };
  Mesh mesh;
  mesh.name = "facade";
  auto add = [&](double x, double y, double z) {
    mesh.vertices.emplace_back(x, y, z);
    return std::uint32_t(mesh.vertices.size() - 1);
  };
  // A triangle, oriented so that its normal has a positive dot product with `up`.
  auto triangle = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c, const Vector& up) {
    const Vector n = CGAL::cross_product(mesh.vertices[b] - mesh.vertices[a], mesh.vertices[c] - mesh.vertices[a]);
    if (n * up < 0) std::swap(b, c);
    mesh.faces.push_back({a, b, c});
  };
  const Vector up(0, 0, 1);
  for (int cx = 0; cx < columns; ++cx)
    for (int cy = 0; cy < rows; ++cy) {
      const double ox = pitch_x * (cx + 0.5), oy = pitch_y * (cy + 0.5);
      std::vector<std::uint32_t> front(m), back(m);
      for (std::size_t k = 0; k < m; ++k) {
        front[k] = add(ox + outline[k][0], oy + outline[k][1], 0);
        back[k] = add(ox + outline[k][0], oy + outline[k][1], -depth);
      }
      const std::uint32_t centre = add(ox, oy, -depth);
      for (std::size_t k = 0; k < m; ++k) {
        const std::size_t k1 = (k + 1) % m;
        triangle(centre, back[k], back[k1], up);  // the back of the recess (convex: a fan)
        // Side wall, facing the window's axis.
        const Vector inward(-(outline[k][0] + outline[k1][0]), -(outline[k][1] + outline[k1][1]), 0);
        triangle(front[k], front[k1], back[k1], inward);
        triangle(front[k], back[k1], back[k], inward);
        // Wall between the outline edge and the cell border: a convex region (between the
        // rays from the centre through both ends), fanned from the outline vertex k.
        const auto rk = on_border(outline[k]), rk1 = on_border(outline[k1]);
        const std::uint32_t bk = add(ox + rk[0], oy + rk[1], 0), bk1 = add(ox + rk1[0], oy + rk1[1], 0);
        triangle(front[k], front[k1], bk1, up);
        std::array<double, 2> c;
        if (corner_between(rk, rk1, c)) {
          const std::uint32_t bc = add(ox + c[0], oy + c[1], 0);
          triangle(front[k], bk1, bc, up);
          triangle(front[k], bc, bk, up);
        } else {
          triangle(front[k], bk1, bk, up);
        }
      }
    }
  return mesh;
}

// In the wall's plane, the distance from p to the outline of the nearest window of
// facade_mesh() (its sharp edges), in window widths (the window width is 1), and whether p
// lies inside the opening (on the recess).
inline double facade_edge_distance(const Point& p, bool* inside = nullptr)
{
  const double cx = std::floor(p.x() / 2.0), cy = std::floor(p.y() / 2.5);
  const double u = p.x() - 2.0 * (std::max(0.0, std::min(15.0, cx)) + 0.5);
  const double v = p.y() - 2.5 * (std::max(0.0, std::min(11.0, cy)) + 0.5);
  // The opening: the rectangle [-0.5, 0.5] x [-0.75, 0.25] and the disk of radius 0.5 at
  // (0, 0.25) (whose lower half lies in the rectangle).
  const double r = std::sqrt(u * u + (v - 0.25) * (v - 0.25));
  const bool in = (std::abs(u) <= 0.5 && v >= -0.75 && v <= 0.25) || r <= 0.5;
  if (inside) *inside = in;
  if (!in) {
    const double dx = std::max(0.0, std::abs(u) - 0.5), dy = std::max(0.0, std::max(-0.75 - v, v - 0.25));
    return std::min(std::sqrt(dx * dx + dy * dy), r - 0.5);
  }
  // Inside: the nearest of the bottom edge, the sides (below the arch) and the arch.
  double d = v + 0.75;
  if (v <= 0.25) d = std::min(d, 0.5 - std::abs(u));
  const double arch = v >= 0.25 ? 0.5 - r : std::sqrt((std::abs(u) - 0.5) * (std::abs(u) - 0.5) + (v - 0.25) * (v - 0.25));
  return std::min(d, arch);
}

/// The catalogue of test shapes. `level` trades accuracy of the ground truth for speed.
inline Mesh make_shape(const std::string& name)
{
  if (name == "facade") return facade_mesh();
  if (name == "sphere") return radial_mesh(name, 6, [](const Vector&) { return 1.0; });
  if (name == "dimpled_sphere") return radial_mesh(name, 7, bump_field(120, -0.04, 0.07));
  if (name == "bumpy_sphere") return radial_mesh(name, 7, bump_field(120, 0.04, 0.07));
  if (name == "blob")  // smooth, no repetition
    return radial_mesh(name, 6, [](const Vector& d) {
      return 1 + 0.18 * d.x() * d.y() + 0.12 * std::sin(2.0 * d.z() + 0.5) * d.x() + 0.1 * d.z() * d.z();
    });
  if (name == "torus") return torus_mesh(name, 384, 192, 1.0, [](double, double) { return 0.4; });
  // A tube thinner than the default coarse scale (a handle, a leg, a trunk).
  if (name == "thin_torus") return torus_mesh(name, 768, 48, 1.0, [](double, double) { return 0.06; });
  if (name == "ridged_torus")
    return torus_mesh(name, 1536, 256, 1.0, [](double u, double) { return 0.4 + 0.025 * std::cos(36 * u); });
  if (name == "studded_plane")
    return height_field_mesh(name, 400, [](double x, double y) {
      const double p = 0.25, sx = x / p - std::round(x / p), sy = y / p - std::round(y / p);
      return 0.04 * std::exp(-(sx * sx + sy * sy) / (2 * 0.15 * 0.15));
    });
  if (name == "plane") return height_field_mesh(name, 20, [](double, double) { return 0.0; });
  throw std::invalid_argument("unknown test shape " + name);
}

// A triangle mesh file as the true surface (polygons fan-triangulated).
inline bool load_mesh(const std::string& path, Mesh& m)
{
  std::vector<Point> points;
  std::vector<std::vector<std::size_t>> polygons;
  if (!std::ifstream(path) || !CGAL::IO::read_polygon_soup(path, points, polygons) || polygons.empty()) return false;
  const auto slash = path.find_last_of('/');
  m.name = path.substr(slash == std::string::npos ? 0 : slash + 1);
  m.name = m.name.substr(0, m.name.find_last_of('.'));
  m.vertices = points;
  for (const auto& f : polygons)
    for (std::size_t k = 2; k < f.size(); ++k)
      m.faces.push_back({std::uint32_t(f[0]), std::uint32_t(f[k - 1]), std::uint32_t(f[k])});
  return true;
}

inline double bbox_diagonal(const Mesh& m)
{
  CGAL::Bbox_3 b;
  for (const auto& p : m.vertices) b += p.bbox();
  return std::sqrt((b.xmax() - b.xmin()) * (b.xmax() - b.xmin()) + (b.ymax() - b.ymin()) * (b.ymax() - b.ymin()) +
                   (b.zmax() - b.zmin()) * (b.zmax() - b.zmin()));
}

// ---- ground truth distance -----------------------------------------------------------
class Ground_truth
{
public:
  using Triangle = K::Triangle_3;
  using Primitive = CGAL::AABB_triangle_primitive<K, std::vector<Triangle>::const_iterator>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

  explicit Ground_truth(const Mesh& m)
  {
    for (const auto& f : m.faces) m_tri.emplace_back(m.vertices[f[0]], m.vertices[f[1]], m.vertices[f[2]]);
    m_tree.rebuild(m_tri.begin(), m_tri.end());
    m_tree.accelerate_distance_queries();
  }
  double distance(const Point& p) const { return std::sqrt(m_tree.squared_distance(p)); }
  Point closest_point(const Point& p) const { return m_tree.closest_point(p); }
  Vector normal_at(const Point& p) const
  {
    const auto pp = m_tree.closest_point_and_primitive(p);
    const Triangle& t = *pp.second;
    Vector n = CGAL::cross_product(t[1] - t[0], t[2] - t[0]);
    return n / std::sqrt(n.squared_length());
  }
  const std::vector<Triangle>& triangles() const { return m_tri; }
  /// Distance to the true surface and the normal of the closest triangle, in one query.
  std::pair<double, Vector> distance_and_normal(const Point& p) const
  {
    const auto pp = m_tree.closest_point_and_primitive(p);
    const Triangle& t = *pp.second;
    Vector n = CGAL::cross_product(t[1] - t[0], t[2] - t[0]);
    const double l = std::sqrt(n.squared_length());
    return {std::sqrt(CGAL::squared_distance(p, pp.first)), l > 0 ? n / l : Vector(0, 0, 1)};
  }

  /// Signed distance to the true surface (positive on the side the triangles' normals point to).
  double signed_distance(const Point& p) const
  {
    const auto pp = m_tree.closest_point_and_primitive(p);
    const Triangle& t = *pp.second;
    const Vector n = CGAL::cross_product(t[1] - t[0], t[2] - t[0]);
    const double d = std::sqrt(CGAL::squared_distance(p, pp.first));
    return (p - pp.first) * n >= 0 ? d : -d;
  }

  struct Errors { double rms = 0, p95 = 0, max = 0; };
  template <class PointRange>
  Errors errors(const PointRange& pts) const
  {
    std::vector<double> d;
    for (const auto& p : pts) d.push_back(distance(point_of(p)));
    Errors e;
    double s = 0;
    for (double x : d) { s += x * x; e.max = (std::max)(e.max, x); }
    e.rms = std::sqrt(s / d.size());
    std::sort(d.begin(), d.end());
    e.p95 = d[std::size_t(0.95 * (d.size() - 1))];
    return e;
  }

private:
  static const Point& point_of(const Point& p) { return p; }
  static const Point& point_of(const Point_with_normal& p) { return p.first; }
  std::vector<Triangle> m_tri;
  Tree m_tree;
};

enum class Normals { exact, estimated };

/// `n` samples uniform by area on the mesh, Gaussian noise of standard deviation `sigma`
/// (absolute) on every coordinate; normals exact (true surface) or jet-estimated from the
/// noisy samples and oriented by the true normals.
/// `density_ratio` > 1 makes the sampling non-uniform: a point drawn uniformly by area is kept
/// with probability rising linearly from 1 / density_ratio to 1 along the x axis of the
/// bounding box (rejection sampling), so the density varies density_ratio : 1 across the
/// shape. The default 1 draws exactly the same samples as before the option existed.
/// If given, `clean` gets the point of the true surface each sample was drawn at.
inline Point_list sample(const Mesh& m, std::size_t n, double sigma, std::uint64_t seed,
                         Normals normals = Normals::estimated, double density_ratio = 1.0,
                         std::vector<Point>* clean = nullptr)
{
  if (clean) clean->clear();
  double xmin = 0, xmax = 0;
  if (density_ratio > 1 && !m.vertices.empty()) {
    xmin = xmax = m.vertices.front().x();
    for (const auto& v : m.vertices) { xmin = (std::min)(xmin, v.x()); xmax = (std::max)(xmax, v.x()); }
  }
  Rng rng(seed);
  std::vector<double> cum;
  double total = 0;
  std::vector<Vector> fn;
  for (const auto& f : m.faces) {
    const Vector c = CGAL::cross_product(m.vertices[f[1]] - m.vertices[f[0]], m.vertices[f[2]] - m.vertices[f[0]]);
    const double a = std::sqrt(c.squared_length());
    total += a;
    cum.push_back(total);
    fn.push_back(a > 0 ? c / a : Vector(0, 0, 1));
  }
  Point_list out;
  std::vector<Vector> truth;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t f = std::lower_bound(cum.begin(), cum.end(), rng.uniform() * total) - cum.begin();
    const auto& tr = m.faces[(std::min)(f, m.faces.size() - 1)];
    double a = rng.uniform(), b = rng.uniform();
    if (a + b > 1) { a = 1 - a; b = 1 - b; }
    const Point& p0 = m.vertices[tr[0]];
    Point p = p0 + a * (m.vertices[tr[1]] - p0) + b * (m.vertices[tr[2]] - p0);
    if (density_ratio > 1) {
      const double u = xmax > xmin ? (p.x() - xmin) / (xmax - xmin) : 1.0;
      if (rng.uniform() >= 1 / density_ratio + (1 - 1 / density_ratio) * u) { --i; continue; }
    }
    const Vector nt = fn[(std::min)(f, m.faces.size() - 1)];
    if (clean) clean->push_back(p);
    if (sigma > 0) p = p + Vector(sigma * rng.gaussian(), sigma * rng.gaussian(), sigma * rng.gaussian());
    out.emplace_back(p, nt);
    truth.push_back(nt);
  }
  if (normals == Normals::estimated) {
    CGAL::jet_estimate_normals<CGAL::Sequential_tag>(
        out, 18, CGAL::parameters::point_map(CGAL::First_of_pair_property_map<Point_with_normal>())
                     .normal_map(CGAL::Second_of_pair_property_map<Point_with_normal>()));
    for (std::size_t i = 0; i < n; ++i)
      if (out[i].second * truth[i] < 0) out[i].second = -out[i].second;
  }
  return out;
}

/// The Stanford bunny's raw range scans (`dir`/bun.conf and the PLY files it lists, ASCII,
/// vertices x y z first), every `stride`-th sample of each scan, registered into one point set
/// as bun.conf says (p' = R(q)^T p + t, see ../shared/data/README.md): misregistered layers,
/// scanner noise and outliers as a real merged scan has them. Normals: jet (18 neighbours)
/// within each scan, oriented towards the scanner (+z in scan coordinates). Empty if a file
/// cannot be read.
inline Point_list bunny_range_scans(const std::string& dir, std::size_t stride = 1)
{
  Point_list all;
  std::ifstream conf(dir + "/bun.conf");
  std::string word;
  while (conf >> word) {
    if (word != "bmesh") { std::getline(conf, word); continue; }
    std::string file;
    double t[3], q[4];
    conf >> file >> t[0] >> t[1] >> t[2] >> q[0] >> q[1] >> q[2] >> q[3];
    std::ifstream in(dir + "/" + file);
    std::string line;
    std::size_t n = 0;
    while (std::getline(in, line) && line.rfind("end_header", 0) != 0) {
      std::istringstream ls(line);
      std::string a, b;
      ls >> a >> b;
      if (a == "element" && b == "vertex") ls >> n;
    }
    if (!in || n == 0) return Point_list();
    Point_list scan;
    for (std::size_t i = 0; i < n && std::getline(in, line); ++i) {
      if (i % stride) continue;
      std::istringstream ls(line);
      double x, y, z;
      ls >> x >> y >> z;
      scan.emplace_back(Point(x, y, z), Vector(0, 0, 1));
    }
    CGAL::jet_estimate_normals<CGAL::Sequential_tag>(
        scan, 18, CGAL::parameters::point_map(CGAL::First_of_pair_property_map<Point_with_normal>())
                      .normal_map(CGAL::Second_of_pair_property_map<Point_with_normal>()));
    // R(q) of the unit quaternion (x, y, z, w) = q, applied transposed.
    const double x = q[0], y = q[1], z = q[2], w = q[3];
    const double R[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)},
                            {2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)},
                            {2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)}};
    auto apply = [&](double a, double b, double c, double* o) {
      for (int r = 0; r < 3; ++r) o[r] = R[0][r] * a + R[1][r] * b + R[2][r] * c;
    };
    for (auto& pn : scan) {
      Vector nn = pn.second;
      if (nn.z() < 0) nn = -nn;
      double P[3], Nn[3];
      apply(pn.first.x(), pn.first.y(), pn.first.z(), P);
      apply(nn.x(), nn.y(), nn.z(), Nn);
      all.emplace_back(Point(P[0] + t[0], P[1] + t[1], P[2] + t[2]), Vector(Nn[0], Nn[1], Nn[2]));
    }
  }
  return all;
}

inline auto point_map() { return CGAL::First_of_pair_property_map<Point_with_normal>(); }
inline auto normal_map() { return CGAL::Second_of_pair_property_map<Point_with_normal>(); }
inline auto np() { return CGAL::parameters::point_map(point_map()).normal_map(normal_map()); }

} // namespace nlpss_test

#endif
