// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#include "nlpss_cli_reconstruct.h"

#include <CGAL/nlpss_surface_reconstruction_delaunay.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>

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

void write_mesh(const std::string& out, const Mesh& mesh, bool ascii)
{
  atomic_write(out, [&](const std::string& tmp) {
    return CGAL::IO::write_polygon_mesh(tmp, mesh, CGAL::parameters::use_binary_mode(!ascii).stream_precision(17));
  });
}

} // namespace nlpss_cli
