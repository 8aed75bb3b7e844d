// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// `nlpss reconstruct`: meshes the zero set of any surface of the package (NLPSS or a local
// model) with CGAL::point_set_surface_reconstruction_delaunay(), or (`--mesher poisson`) the
// filtered samples with CGAL::poisson_surface_reconstruction_delaunay(). The surface is
// type-erased (Any_surface) so that the meshers are compiled once, in
// nlpss_cli_reconstruct.cpp, and not once per local model.
#ifndef NLPSS_CLI_RECONSTRUCT_H
#define NLPSS_CLI_RECONSTRUCT_H

#include "nlpss_cli_io.h"

#include <CGAL/NLPSS/internal/Local_PSS_base.h>
#include <CGAL/Surface_mesh.h>

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace nlpss_cli {

using Mesh = CGAL::Surface_mesh<Point>;

/// Any point set surface of the package behind one type: what
/// CGAL::Point_set_surface_implicit_function_3 needs (Geom_traits, evaluate, samples, scale).
class Any_surface
{
public:
  using Geom_traits = K;
  template <class Surface>
  explicit Any_surface(const Surface& s, double reference_scale)
    : m_eval([s](const CGAL::NLPSS::Vector3& x) { return s.evaluate(x); }), m_samples(s.sample_set()), m_t(reference_scale) {}
  CGAL::NLPSS::PSS_evaluation evaluate(const CGAL::NLPSS::Vector3& x) const { return m_eval(x); }
  const CGAL::PSS_sample_set_3& samples() const { return *m_samples; }
  double scale() const { return m_t; }

private:
  std::function<CGAL::NLPSS::PSS_evaluation(const CGAL::NLPSS::Vector3&)> m_eval;
  std::shared_ptr<const CGAL::PSS_sample_set_3> m_samples;
  double m_t;
};

struct Reconstruction_options
{
  std::uint64_t seed = 0;
  bool mesh_3 = true;  // else Surface_mesher
};

/// Meshes `surface` into `mesh`; throws Interrupted or Runtime_error. Returns a one-line summary.
std::string reconstruct_mesh(const Any_surface& surface, Mesh& mesh, const Reconstruction_options& o, Progress& progress);

/// CGAL's Poisson reconstruction of oriented (filtered) points: as its example, the average
/// spacing over 6 neighbours and its criteria, but for the facet distance (0.15 spacings
/// instead of 0.375: at CGAL's default the mesh of NLPSS-filtered
/// samples of a noisy sphere was coarse, its faces 2.5 times as far from the truth as at 0.15;
/// Poisson meshes noisy points finer, as the noise refines its facets). Throws Interrupted or
/// Runtime_error; returns a one-line summary. `seed` seeds the mesher's initial points.
std::string poisson_mesh(const std::vector<std::pair<Point, Vector>>& points, Mesh& mesh, std::uint64_t seed);
constexpr double poisson_angle = 20, poisson_radius = 30, poisson_distance = 0.15;

/// Writes `.off`, `.ply` (binary unless `ascii`) or `.obj` through a temporary file.
void write_mesh(const std::string& out, const Mesh& mesh, bool ascii);

} // namespace nlpss_cli

#endif
