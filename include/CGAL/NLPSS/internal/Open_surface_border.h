// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_NLPSS_INTERNAL_OPEN_SURFACE_BORDER_H
#define CGAL_NLPSS_INTERNAL_OPEN_SURFACE_BORDER_H

// Where an open surface ends on a mesh of its implicit closure. The zero set of a point set
// surface continues smoothly past the border of the data until the far field closes it; the
// meshes keep only the part over the data, cut along a field b that is positive off the data.

#include <CGAL/PSS_sample_set_3.h>
#include <CGAL/NLPSS/internal/parallel_for.h>

#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/Euler_operations.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/Polygon_mesh_processing/compute_normal.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>

#include <cmath>
#include <vector>

namespace CGAL {
namespace NLPSS {
namespace internal {

// The border field at a point x of the mesh with unit normal n: over the samples within R,
// their mean offset from x along the tangent plane (the noise along the normal drops out),
//
//   b(x) = |mean_i (p_i - x - ((p_i - x) . n) n)| / R - 4 / (3 pi),
//
// positive where the data lie on one side of x more than they do at a straight border
// (4 / (3 pi) is the centroid of a half-disc; where no sample is within R, b = 1). Inside the
// data the mean offset is noise, about 0.5 / sqrt(samples within R) of R, and holes narrower
// than about 0.6 R (random gaps, the space between a scan's lines, small holes) are not one
// sided enough to be cut. The samples' tangential noise moves them past the true border, so
// a cut at a distance from the outermost samples would lie outside it; the centroid does not
// move (measured: 50 000 samples of the studded plane, sigma 0.5 % = 1.1 s, the cut 0.3 s
// outside the true border on average, against 2.9 s for a cut one local spacing past the
// outermost samples). The samples are not weighted by the area they stand for: near a border
// every local density estimate sees half a disc and weights the outermost samples more,
// which moved the cut to 1.2 s outside; a change of density pulls the centroid only by
// 4 / (3 pi) (r - 1) / (r + 1) at a step of ratio r.
inline double border_value(const PSS_sample_set_3& S, double R, const Vector3& x, const Vector3& n,
                           std::vector<Neighbor>& nb)
{
  S.radius_search(x, R, nb);
  if (nb.empty()) return 1.0;
  Vector3 mean = Vector3::Zero();
  for (const Neighbor& q : nb) {
    const Vector3 v = S.point(q.first) - x;
    mean += v - v.dot(n) * n;
  }
  mean /= double(nb.size());
  return mean.norm() / R - 4 / (3 * 3.14159265358979323846);
}

// Cuts `mesh` along b = 0 (b from `value(point, unit normal)`, linear along the edges) and
// removes the part where b > 0. Returns the number of faces removed or cut.
template <class Point, class Value>
std::size_t clip_at_border(CGAL::Surface_mesh<Point>& mesh, const Value& value)
{
  using Mesh = CGAL::Surface_mesh<Point>;
  using V = typename Mesh::Vertex_index;
  using H = typename Mesh::Halfedge_index;
  using F = typename Mesh::Face_index;
  namespace PMP = CGAL::Polygon_mesh_processing;
  const std::vector<V> vs(vertices(mesh).begin(), vertices(mesh).end());
  auto b = mesh.template add_property_map<V, double>("v:nlpss_border", -1.0).first;
  parallel_for<CGAL::Parallel_if_available_tag>(vs.size(), [&](std::size_t k) {
    const auto nv = PMP::compute_vertex_normal(vs[k], mesh);
    put(b, vs[k], value(to_vector3(mesh.point(vs[k])), to_vector3(nv)));
  });
  // Classes: out (b > 0), on the cut (b == 0: split points and inside vertices snapped to
  // a crossing within 5 % of them, which would leave a sliver), in (b < 0).
  std::vector<H> crossing;
  for (auto e : edges(mesh)) {
    const H h = halfedge(e, mesh);
    const double b0 = get(b, source(h, mesh)), b1 = get(b, target(h, mesh));
    if ((b0 > 0) == (b1 > 0)) continue;
    const double t = b0 / (b0 - b1);  // from the source
    if (b0 <= 0 && t < 0.05) put(b, source(h, mesh), 0.0);
    else if (b1 <= 0 && t > 0.95) put(b, target(h, mesh), 0.0);
    else crossing.push_back(h);
  }
  std::size_t touched = 0;
  bool any_out = false;
  for (V v : vs) any_out = any_out || get(b, v) > 0;
  if (!any_out) {
    mesh.remove_property_map(b);
    return 0;
  }
  for (H h : crossing) {
    const V v0 = source(h, mesh), v1 = target(h, mesh);
    const double b0 = get(b, v0), b1 = get(b, v1);
    if ((b0 > 0) == (b1 > 0) || b0 == 0 || b1 == 0) continue;  // a snapped end
    const double t = b0 / (b0 - b1);
    const Point p0 = mesh.point(v0), p1 = mesh.point(v1);
    const H hn = CGAL::Euler::split_edge(h, mesh);
    const V vn = target(hn, mesh);
    mesh.point(vn) = Point(p0.x() + t * (p1.x() - p0.x()), p0.y() + t * (p1.y() - p0.y()), p0.z() + t * (p1.z() - p0.z()));
    put(b, vn, 0.0);
  }
  // Split every face with an out vertex between its two cut vertices, if they are not adjacent.
  std::vector<F> fs(faces(mesh).begin(), faces(mesh).end());
  std::vector<F> drop;
  for (F fc : fs) {
    std::vector<H> cut;
    bool out = false;
    for (H h : halfedges_around_face(halfedge(fc, mesh), mesh)) {
      const double bv = get(b, target(h, mesh));
      if (bv == 0) cut.push_back(h);
      out = out || bv > 0;
    }
    if (!out) continue;
    ++touched;
    if (cut.size() == 2 && next(cut[0], mesh) != cut[1] && next(cut[1], mesh) != cut[0])
      CGAL::Euler::split_face(cut[0], cut[1], mesh);
  }
  for (F fc : faces(mesh)) {
    bool out = false;
    for (V v : vertices_around_face(halfedge(fc, mesh), mesh)) out = out || get(b, v) > 0;
    if (out) drop.push_back(fc);
  }
  for (F fc : drop) CGAL::Euler::remove_face(halfedge(fc, mesh), mesh);
  mesh.remove_property_map(b);
  std::vector<F> polygons;
  for (F fc : faces(mesh))
    if (CGAL::halfedges_around_face(halfedge(fc, mesh), mesh).size() > 3) polygons.push_back(fc);
  for (F fc : polygons) PMP::triangulate_face(fc, mesh);
  return touched;
}

} // namespace internal
} // namespace NLPSS
} // namespace CGAL

#endif // CGAL_NLPSS_INTERNAL_OPEN_SURFACE_BORDER_H
