// Reconstruction with the non-local point set surface: one call (Surface_mesher), then the
// same function meshed with CGAL's make_surface_mesh directly, as for Poisson.
//   nlpss_surface_reconstruction [input.xyz (points with oriented normals)] [output.off]
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/nlpss_surface_reconstruction_delaunay.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/IO/read_points.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>

#include <cmath>
#include <iostream>
#include <vector>

using K = CGAL::Epick;
using Point = K::Point_3;
using Pwn = std::pair<Point, K::Vector_3>;
using Mesh = CGAL::Surface_mesh<Point>;

int main(int argc, char** argv)
{
  std::vector<Pwn> points;
  const auto pm = CGAL::First_of_pair_property_map<Pwn>();
  const auto nm = CGAL::Second_of_pair_property_map<Pwn>();
  if (argc > 1) {
    if (!CGAL::IO::read_points(argv[1], std::back_inserter(points), CGAL::parameters::point_map(pm).normal_map(nm))) {
      std::cerr << "cannot read " << argv[1] << "\n";
      return 1;
    }
  } else {  // a noisy sphere (Fibonacci lattice, radial normals)
    const int n = 1500;
    for (int i = 0; i < n; ++i) {
      const double z = 1 - 2 * (i + 0.5) / n, r = std::sqrt(1 - z * z), a = 2.399963 * i;
      const double e = 0.01 * std::sin(37.0 * i);  // deterministic "noise"
      const K::Vector_3 d(r * std::cos(a), r * std::sin(a), z);
      points.emplace_back(CGAL::ORIGIN + (1 + e) * d, d);
    }
  }

  // 1. One call: NLPSS (default parameters), Surface_mesher, criteria relative to the spacing.
  Mesh mesh;
  CGAL::NLPSS::Reconstruction_report report;
  const bool ok = CGAL::nlpss_surface_reconstruction_delaunay(
      points, mesh,
      CGAL::NLPSS::parameters::facet_radius(3.0).report(&report).point_map(pm).normal_map(nm).callback(
          [](double p) { std::cerr << "\r" << int(100 * p) << "% "; return true; }),
      CGAL::NLPSS::Parameters());
  std::cerr << "\n";
  if (!ok) { std::cerr << "reconstruction failed: " << report.message << "\n"; return 1; }
  std::cout << report.number_of_vertices << " vertices, " << report.number_of_faces << " faces, "
            << (report.closed ? "closed" : "with borders") << "; NLPSS " << report.build_seconds << " s, meshing "
            << report.mesh_seconds << " s (" << report.evaluations << " evaluations)\n";
  CGAL::IO::write_polygon_mesh(argc > 2 ? argv[2] : "nlpss.off", mesh, CGAL::parameters::stream_precision(17));

  // 2. The design card's user: the NLPSS as an ImplicitFunction for make_surface_mesh.
  using NLPSS = CGAL::Non_local_point_set_surface_3<K>;
  const NLPSS surface(points, CGAL::NLPSS::Parameters(), CGAL::parameters::point_map(pm).normal_map(nm));
  const CGAL::Point_set_surface_implicit_function_3<NLPSS> f(surface);  // cheap to copy
  using Tr = CGAL::Surface_mesh_default_triangulation_3;
  Tr tr;
  CGAL::Surface_mesh_complex_2_in_triangulation_3<Tr> c2t3(tr);
  const double s = surface.samples().average_spacing();
  const Point inner = f.get_inner_point();  // f(inner) < 0, as Implicit_surface_3 requires
  const K::Sphere_3 bs = f.bounding_sphere();
  const double R = std::sqrt(CGAL::squared_distance(inner, bs.center())) + std::sqrt(bs.squared_radius());
  CGAL::Implicit_surface_3<K, std::function<K::FT(Point)>> implicit_surface(f, K::Sphere_3(inner, R * R), 0.01 * s / R);
  const CGAL::Surface_mesh_default_criteria_3<Tr> criteria(25., 3 * s, 0.2 * s);
  CGAL::make_surface_mesh(c2t3, implicit_surface, criteria, CGAL::Manifold_with_boundary_tag());
  std::cout << "make_surface_mesh: " << c2t3.number_of_facets() << " facets, " << f.number_of_evaluations()
            << " evaluations\n";
  return 0;
}
