// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Reconstruction benchmark: evaluations per second of the implicit function and meshing time
// of nlpss_surface_reconstruction_delaunay, on noisy samples of a ground-truth shape.
//   bench_reconstruction N [shape=bumpy_sphere|mesh:PATH] [sigma=0.5]
//                          [model=nlpss|apss|poisson|nlpss_poisson|apss_poisson] [mesher=sm|m3]
//                          [eval=exact|interpolated] [radius=4] [distance=0.1] [error=distance/5] [evals=2000] [mesh=0|1]
//                          [density=1] [trim=0.5] [reference=defaults] [t0=22] [out=FILE.off]
// density: the sampling density ratio across the shape; trim: NLPSS::parameters::trim_factor.
// model=nlpss: `Parameters::for_meshing()`, as `nlpss reconstruct` (t0, in spacings, overrides
// its t0); reference=defaults also prints the RMS of the samples filtered with the filtering
// defaults (`nlpss smooth`).
// model=poisson: CGAL's poisson_surface_reconstruction_delaunay on the raw points, its defaults;
// nlpss_poisson, apss_poisson: the same on the points filtered by NLPSS (the filtering
// defaults) or by APSS at its cross-validated scale (positions and normals).
// The mesh RMS is over 50 000 points sampled on the faces (and over the vertices); for NLPSS,
// the RMS of its filtered samples is printed beside it.
// One line per measurement, "key value" pairs, for scripts/bench.sh.
#include <CGAL/APSS_surface_3.h>
#include <CGAL/Non_local_point_set_surface_3.h>
#include <CGAL/NLPSS/Scale_selection.h>
#include <CGAL/nlpss_point_set_processing.h>
#include <CGAL/nlpss_surface_reconstruction_delaunay.h>
#include <CGAL/point_set_surface_projection.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Polygon_mesh_processing/distance.h>
#include <CGAL/compute_average_spacing.h>
#include <CGAL/poisson_surface_reconstruction.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>
#include <nlpss_test_shapes.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <string>

using namespace nlpss_test;
using Clock = std::chrono::steady_clock;
static double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Evaluations per second of f at points within t1 of the samples (where the meshers call it),
// on one thread and on all threads.
template <class Function>
void measure_evaluations(const Function& f, std::size_t count, const char* label)
{
  const CGAL::PSS_sample_set_3& S = f.samples();
  std::vector<CGAL::NLPSS::Vector3> x(count);
  Rng rng(7);
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t i = (k * S.size()) / count;
    x[k] = S.point(i) + (2 * rng.uniform() - 1) * 3 * S.average_spacing() * S.normal(i);
  }
  std::vector<double> v(count);
  CGAL::NLPSS::internal::parallel_for<CGAL::Parallel_tag>((std::min<std::size_t>)(16, count), [&](std::size_t k) { v[k] = f.value(x[k]); });  // warm-up
  auto t = Clock::now();
  CGAL::NLPSS::internal::parallel_for<CGAL::Sequential_tag>(count / 4, [&](std::size_t k) { v[k] = f.value(x[k]); });
  const double one = double(count / 4) / since(t);
  t = Clock::now();
  CGAL::NLPSS::internal::parallel_for<CGAL::Parallel_tag>(count, [&](std::size_t k) { v[k] = f.value(x[k]); });
  const double all = double(count) / since(t);
  std::printf("%s evals_per_s_1thread %.1f evals_per_s_all %.1f\n", label, one, all);
}

// The edges of the true surface that bound one face only (the holes and borders of a scan).
std::vector<K::Segment_3> border_edges(const Mesh& m)
{
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> uses;
  for (const auto& f : m.faces)
    for (int k = 0; k < 3; ++k) ++uses[std::minmax(f[k], f[(k + 1) % 3])];
  std::vector<K::Segment_3> border;
  for (const auto& [e, n] : uses)
    if (n == 1) border.emplace_back(m.vertices[e.first], m.vertices[e.second]);
  return border;
}

// RMS distance to the truth, in % of the diagonal, of the vertices and of 50 000 points
// sampled on the faces (uniformly by area, fixed seed). Where the truth has holes or borders,
// also over the points whose closest true point is not on a border (face_rms_covered_pc,
// with the fraction of the points it keeps): the error where the truth has a surface, apart
// from what the mesh adds over its holes.
void print_mesh_errors(const CGAL::Surface_mesh<Point>& mesh, const Ground_truth& gt, double diag,
                       const std::vector<K::Segment_3>& border, const char* label)
{
  double s2 = 0;
  for (auto v : vertices(mesh)) s2 += std::pow(gt.distance(mesh.point(v)), 2);
  std::vector<Point> on_faces;
  CGAL::Polygon_mesh_processing::sample_triangle_mesh(
      mesh, std::back_inserter(on_faces),
      CGAL::parameters::number_of_points_on_faces(50000).do_sample_vertices(false).do_sample_edges(false).random_seed(1));
  double f2 = 0, c2 = 0;
  std::size_t covered = 0;
  for (const Point& p : on_faces) {
    const double d2 = std::pow(gt.distance(p), 2);
    f2 += d2;
    if (border.empty()) continue;
    const Point q = gt.closest_point(p);
    double b2 = HUGE_VAL;
    for (const auto& e : border) b2 = (std::min)(b2, CGAL::squared_distance(q, e));
    if (b2 > 1e-12 * diag * diag) { c2 += d2; ++covered; }
  }
  std::printf("%s vertex_rms_pc %.4f face_rms_pc %.4f\n", label, 100 * std::sqrt(s2 / double(mesh.number_of_vertices())) / diag,
              100 * std::sqrt(f2 / double(on_faces.size())) / diag);
  if (!border.empty())
    std::printf("%s face_rms_covered_pc %.4f covered_fraction %.4f\n", label,
                100 * std::sqrt(c2 / double((std::max<std::size_t>)(covered, 1))) / diag, double(covered) / double(on_faces.size()));
}

template <class Surface>
int run(const Surface& surface, double build_s, const Ground_truth& gt, double diag,
        const std::vector<K::Segment_3>& border, std::map<std::string, std::string>& kv, const char* label)
{
  const auto f = CGAL::make_point_set_surface_implicit_function_3(surface);
  std::printf("%s build_s %.2f\n", label, build_s);
  measure_evaluations(f, std::size_t(std::stoul(kv["evals"])), label);
  if (kv["mesh"] == "0") return 0;
  CGAL::Surface_mesh<Point> mesh;
  CGAL::NLPSS::Reconstruction_report rep;
  const auto mesher = kv["mesher"] == "m3" ? CGAL::NLPSS::Mesher::mesh_3 : CGAL::NLPSS::Mesher::surface_mesher;
  const bool ok = CGAL::point_set_surface_reconstruction_delaunay(
      f, mesh, CGAL::NLPSS::parameters::facet_radius(std::stod(kv["radius"])).facet_distance(std::stod(kv["distance"]))
                   .error_bound(kv.count("error") ? std::stod(kv["error"]) : std::stod(kv["distance"]) / 5)
                   .trim_factor(kv.count("trim") ? std::stod(kv["trim"]) : 0.5)
                   .mesher(mesher).report(&rep));
  if (!ok) { std::fprintf(stderr, "meshing failed: %s\n", rep.message.c_str()); return 1; }
  std::printf("%s mesher %s vertices %zu faces %zu closed %d evaluations %zu mesh_s %.2f normals_s %.2f "
              "evals_per_s_meshing %.1f removed %zu border %zu spacing %.6g trim_distance %.6g\n",
              label, kv["mesher"].c_str(), rep.number_of_vertices, rep.number_of_faces, int(rep.closed),
              rep.evaluations, rep.mesh_seconds, rep.normal_seconds, double(rep.evaluations) / rep.mesh_seconds,
              rep.removed_faces, rep.border_faces, rep.spacing, rep.trim_distance);
  print_mesh_errors(mesh, gt, diag, border, label);
  if (kv.count("out")) CGAL::IO::write_polygon_mesh(kv["out"], mesh, CGAL::parameters::stream_precision(17));
  return 0;
}

int main(int argc, char** argv)
{
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s N [shape=bumpy_sphere] [sigma=0.5] [model=nlpss|apss|poisson] [mesher=sm|m3] "
                         "[eval=exact|interpolated] [radius=4] [distance=0.1] [error=distance/5] [evals=2000] [mesh=0|1] [density=1] [trim=0.5] [reference=defaults] [t0=22] [out=FILE.off]\n", argv[0]);
    return 2;
  }
  std::map<std::string, std::string> kv{{"shape", "bumpy_sphere"}, {"sigma", "0.5"}, {"model", "nlpss"},
                                        {"mesher", "sm"}, {"radius", "4"}, {"distance", "0.1"}, {"evals", "2000"}, {"mesh", "1"}, {"eval", "default"}};
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    const auto e = a.find('=');
    if (e == std::string::npos) { std::fprintf(stderr, "not key=value: %s\n", argv[i]); return 2; }
    kv[a.substr(0, e)] = a.substr(e + 1);
  }
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // one line per measurement, as it happens
  const std::size_t N = std::stoul(argv[1]);
  Mesh shape;
  if (kv["shape"].rfind("mesh:", 0) == 0) {  // a triangle mesh read by CGAL, the true surface
    if (!load_mesh(kv["shape"].substr(5), shape)) {
      std::fprintf(stderr, "cannot read the mesh %s\n", kv["shape"].substr(5).c_str());
      return 1;
    }
  } else {
    shape = make_shape(kv["shape"]);
  }
  const double diag = bbox_diagonal(shape);
  const Ground_truth gt(shape);
  const std::vector<K::Segment_3> border = border_edges(shape);
  const Point_list pts = sample(shape, N, std::stod(kv["sigma"]) / 100 * diag, 1, Normals::estimated,
                                kv.count("density") ? std::stod(kv["density"]) : 1.0);
  const auto samples = std::make_shared<const CGAL::PSS_sample_set_3>(pts, np());
  char label[128];
  std::snprintf(label, sizeof label, "%s N %zu sigma %s model %s eval %s", kv["shape"].c_str(), N,
                kv["sigma"].c_str(), kv["model"].c_str(), kv["eval"].c_str());
  try {
    const auto t = Clock::now();
    const std::string& model = kv["model"];
    if (model == "poisson" || model == "nlpss_poisson" || model == "apss_poisson") {
      Point_list input = pts;
      if (model != "poisson") {  // filtered first, positions and normals
        bool ok = true;
        if (model == "nlpss_poisson") {
          ok = bool(CGAL::nlpss_smooth_point_set<CGAL::Parallel_tag>(input, CGAL::NLPSS::Parameters(), np()));
        } else {
          const CGAL::APSS_surface_3<K> apss(samples, CGAL::NLPSS::Length::spacings(1));
          const double ta = CGAL::NLPSS::select_local_scale<CGAL::Parallel_tag>(apss).scale;
          ok = CGAL::project_onto_point_set_surface<CGAL::Parallel_tag>(input, apss.at_scale(CGAL::NLPSS::Length::absolute(ta)), np());
        }
        if (!ok) { std::fprintf(stderr, "filtering failed\n"); return 1; }
        double r2 = 0;
        for (const auto& p : input) r2 += std::pow(gt.distance(p.first), 2);
        std::printf("%s filter_s %.2f filtered_rms_pc %.4f\n", label, since(t), 100 * std::sqrt(r2 / double(input.size())) / diag);
      }
      // As CGAL's example: the average spacing over 6 neighbours, the default criteria; for the
      // filtered points the facet distance of `nlpss reconstruct --mesher poisson` (0.15
      // spacings instead of 0.375, see examples/.../nlpss_cli_reconstruct.h).
      const double spacing = CGAL::compute_average_spacing<CGAL::Sequential_tag>(input, 6, np());
      const double distance = model == "poisson" ? 0.375 : 0.15;
      CGAL::Surface_mesh<Point> mesh;
      CGAL::get_default_random() = CGAL::Random(0);  // the mesher's initial points: reproducible
      if (!CGAL::poisson_surface_reconstruction_delaunay(input.begin(), input.end(), point_map(), normal_map(), mesh, spacing,
                                                         20.0, 30.0, distance)) {
        std::fprintf(stderr, "Poisson failed\n");
        return 1;
      }
      std::printf("%s vertices %zu faces %zu total_s %.2f\n", label, std::size_t(mesh.number_of_vertices()),
                  std::size_t(mesh.number_of_faces()), since(t));
      print_mesh_errors(mesh, gt, diag, border, label);
      if (kv.count("out")) CGAL::IO::write_polygon_mesh(kv["out"], mesh, CGAL::parameters::stream_precision(17));
      return 0;
    }
    if (kv["model"] == "apss")  // at the NLPSS default coarse scale t0
      return run(CGAL::APSS_surface_3<K>(samples, CGAL::NLPSS::Parameters().t0), 0.0, gt, diag, border, kv, label);
    // As `nlpss reconstruct`: the meshing defaults (the filtering ones, interpolated evaluation).
    CGAL::NLPSS::Parameters prm = CGAL::NLPSS::Parameters::for_meshing();
    if (kv["eval"] == "interpolated") prm.evaluation = CGAL::NLPSS::Evaluation::interpolated;
    else if (kv["eval"] == "exact") prm.evaluation = CGAL::NLPSS::Evaluation::exact;
    if (kv.count("t0")) prm.t0 = CGAL::NLPSS::Length::spacings(std::stod(kv["t0"]));
    const CGAL::Non_local_point_set_surface_3<K> nl(samples, prm);
    const double build_s = since(t);
    const auto filtered_rms_pc = [&](const CGAL::Non_local_point_set_surface_3<K>& f) {
      double r2 = 0;
      for (std::size_t i = 0; i < samples->size(); ++i) {
        const CGAL::NLPSS::Vector3 q = f.project_sample(i).point;
        r2 += std::pow(gt.distance(Point(q.x(), q.y(), q.z())), 2);
      }
      return 100 * std::sqrt(r2 / double(samples->size())) / diag;
    };
    std::printf("%s filtered_rms_pc %.4f\n", label, filtered_rms_pc(nl));
    if (kv["reference"] == "defaults")  // the filter of `nlpss smooth` (t0 = 22 s), for the mesh's ratio to it
      std::printf("%s filtered_default_rms_pc %.4f\n", label,
                  filtered_rms_pc(CGAL::Non_local_point_set_surface_3<K>(samples, CGAL::NLPSS::Parameters())));
    return run(nl, build_s, gt, diag, border, kv, label);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
