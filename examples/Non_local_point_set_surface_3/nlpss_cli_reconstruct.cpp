// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#include "nlpss_cli_reconstruct.h"

#include <CGAL/nlpss_surface_reconstruction_delaunay.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/compute_average_spacing.h>
#include <CGAL/poisson_surface_reconstruction.h>

namespace nlpss_cli {

std::string reconstruct_mesh(const Any_surface& surface, Mesh& mesh, const Reconstruction_options& o, Progress& progress)
{
  CGAL::NLPSS::Reconstruction_report rep;
  const bool ok = CGAL::point_set_surface_reconstruction_delaunay(
      surface, mesh,
      CGAL::NLPSS::parameters::mesher(o.mesh_3 ? CGAL::NLPSS::Mesher::mesh_3 : CGAL::NLPSS::Mesher::surface_mesher)
          .report(&rep)
          .callback(progress.callback())
          .random_seed(int(o.seed % 2147483647u)));
  check_interrupted();
  if (rep.cancelled) throw Interrupted();
  if (!ok) throw Runtime_error("reconstruction failed: " + (rep.message.empty() ? std::string("no surface found") : rep.message));
  std::string s = std::to_string(rep.number_of_vertices) + " vertices, " + std::to_string(rep.number_of_faces) + " faces, " +
                  (rep.closed ? "closed" : "with border");
  if (!rep.message.empty()) s += "; " + rep.message;
  return s;
}

std::string poisson_mesh(const std::vector<std::pair<Point, Vector>>& points, Mesh& mesh, std::uint64_t seed)
{
  using Pwn = std::pair<Point, Vector>;
  const CGAL::First_of_pair_property_map<Pwn> pm;
  const CGAL::Second_of_pair_property_map<Pwn> nm;
  const double spacing = CGAL::compute_average_spacing<CGAL::Parallel_if_available_tag>(points, 6, CGAL::parameters::point_map(pm));
  // The mesher's initial points come from CGAL's default random generator, seeded with the
  // time: seeded here, the mesh is reproducible.
  const CGAL::Random previous = CGAL::get_default_random();
  CGAL::get_default_random() = CGAL::Random(unsigned(seed % 4294967291u));
  const bool ok = CGAL::poisson_surface_reconstruction_delaunay(points.begin(), points.end(), pm, nm, mesh, spacing, poisson_angle,
                                                               poisson_radius, poisson_distance);
  CGAL::get_default_random() = previous;
  check_interrupted();
  if (!ok || mesh.number_of_faces() == 0) throw Runtime_error("CGAL's Poisson reconstruction failed");
  return std::to_string(mesh.number_of_vertices()) + " vertices, " + std::to_string(mesh.number_of_faces()) + " faces, " +
         (CGAL::is_closed(mesh) ? "closed" : "with border") + "; CGAL's Poisson over the filtered samples";
}

void write_mesh(const std::string& out, const Mesh& mesh, bool ascii)
{
  atomic_write(out, [&](const std::string& tmp) {
    return CGAL::IO::write_polygon_mesh(tmp, mesh, CGAL::parameters::use_binary_mode(!ascii).stream_precision(17));
  });
}

} // namespace nlpss_cli
