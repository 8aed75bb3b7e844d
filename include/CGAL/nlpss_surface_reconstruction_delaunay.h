// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_NLPSS_SURFACE_RECONSTRUCTION_DELAUNAY_H
#define CGAL_NLPSS_SURFACE_RECONSTRUCTION_DELAUNAY_H

#include <CGAL/Non_local_point_set_surface_3.h>
#include <CGAL/Point_set_surface_implicit_function_3.h>
#include <CGAL/NLPSS/internal/mesher_compatibility.h>
#include <CGAL/NLPSS/internal/Open_surface_border.h>
#include <CGAL/NLPSS/named_parameters.h>
#include <CGAL/NLPSS/internal/parallel_for.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/Euler_operations.h>
#include <CGAL/boost/graph/copy_face_graph.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/Random.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <future>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace CGAL {

namespace NLPSS {

/// \ingroup PkgNLPSSRef
/// Which CGAL mesher the reconstruction functions call.
enum class Mesher {
  /// `CGAL::make_surface_mesh` on an `Implicit_surface_3` (sequential; deprecated in CGAL 6.0).
  surface_mesher,
  /// `CGAL::make_mesh_3` on `Labeled_mesh_domain_3::create_implicit_mesh_domain`, surface only,
  /// with the parallel (TBB) triangulation when TBB is available.
  mesh_3
};

using Mesh_topology = internal::Mesh_topology;

/// \ingroup PkgNLPSSRef
/// What a reconstruction did (pass a pointer with `NLPSS::parameters::report()`).
struct Reconstruction_report
{
  /// Whether a non-empty mesh was written.
  bool success = false;
  /// Whether the callback stopped the run.
  bool cancelled = false;
  /// The mesher that ran.
  Mesher mesher = Mesher::surface_mesher;
  /// The number of vertices of the output.
  std::size_t number_of_vertices = 0, number_of_faces = 0;
  /// \var number_of_faces
  /// The number of faces of the output.

  /// Faces cut or removed along the border of the data (open surfaces, see
  /// `point_set_surface_reconstruction_delaunay()`, step 3).
  std::size_t border_faces = 0;
  /// Faces removed by the open-surface rule (centroid farther than `trim_distance` from every sample).
  std::size_t removed_faces = 0;
  /// Whether the output has no border.
  bool closed = false;
  /// Whether the faces were reversed to point along the gradient (outward).
  bool reoriented = false;
  /// Calls of the implicit function during meshing (the oracle calls).
  std::size_t evaluations = 0;
  /// The number of vertices the progress estimate expected (from the curvature of f at 64
  /// samples; within about 0.5-1.5 x of the output's on closed surfaces).
  double expected_vertices = 0;
  /// The average spacing s of the samples.
  double spacing = 0, t0 = 0, trim_distance = 0;
  /// \var t0
  /// The reference scale t0 of the surface.
  /// \var trim_distance
  /// The distance of the open-surface rule, `max(trim_factor t0, 2 s)` (0: not applied).

  /// The minimum facet angle, degrees.
  double angle_bound = 0, radius_bound = 0, distance_bound = 0, error_bound = 0;
  /// \var radius_bound
  /// The radius bound of the surface Delaunay balls, absolute.
  /// \var distance_bound
  /// The facet-centre to surface distance bound, absolute.
  /// \var error_bound
  /// The tolerance of the surface intersections, absolute.

  /// Seconds spent building the surface (`nlpss_surface_reconstruction_delaunay()` only).
  double build_seconds = 0, mesh_seconds = 0, normal_seconds = 0;
  /// \var mesh_seconds
  /// Seconds spent meshing.
  /// \var normal_seconds
  /// Seconds spent computing the vertex normals.

  /// What happened, in words: the reason of a failure, or the faces removed from an open surface.
  std::string message;
};

namespace parameters {

// The package parameters of the reconstruction (chained as every package parameter, see
// <CGAL/NLPSS/named_parameters.h>).
#define CGAL_NLPSS_RECONSTRUCTION_NP(NAME)                                                   \
  template <class K>                                                                         \
  Named_parameters<K, CGAL::internal_np::nlpss_##NAME##_t> NAME(const K& k)                  \
  {                                                                                          \
    return Named_parameters<K, CGAL::internal_np::nlpss_##NAME##_t>(k);                      \
  }
/// Minimum facet angle in degrees (default 25; keep it <= 30).
CGAL_NLPSS_RECONSTRUCTION_NP(facet_angle)
/// Upper bound of the surface Delaunay ball radius, in average spacings (default 4).
CGAL_NLPSS_RECONSTRUCTION_NP(facet_radius)
/// Upper bound of the facet-centre to surface distance, in average spacings (default 0.1).
CGAL_NLPSS_RECONSTRUCTION_NP(facet_distance)
/// Tolerance of the surface intersections along the Voronoi edges, in average spacings (default facet_distance / 5).
CGAL_NLPSS_RECONSTRUCTION_NP(error_bound)
/// kappa of the open-surface rules: faces farther than D = max(kappa t0, 2 s) from every sample are removed, and the
/// surface is cut where the samples within max(D, 4 s) lie on one side (default 0.5; 0 disables both).
CGAL_NLPSS_RECONSTRUCTION_NP(trim_factor)
/// c of `Point_set_surface_implicit_function_3` (default 2).
CGAL_NLPSS_RECONSTRUCTION_NP(data_radius_factor)
/// `NLPSS::Mesher` (default `surface_mesher` where available, else `mesh_3`).
CGAL_NLPSS_RECONSTRUCTION_NP(mesher)
/// `NLPSS::Mesh_topology` (default `manifold_with_boundary`, as Poisson).
CGAL_NLPSS_RECONSTRUCTION_NP(topology)
/// `NLPSS::Reconstruction_report*` filled by the call.
CGAL_NLPSS_RECONSTRUCTION_NP(report)
#undef CGAL_NLPSS_RECONSTRUCTION_NP

} // namespace parameters

namespace internal {

template <class T>
struct Is_psif : std::false_type {};
template <class S>
struct Is_psif<Point_set_surface_implicit_function_3<S>> : std::true_type {};

template <class P>
struct Is_surface_mesh : std::false_type {};
template <class P>
struct Is_surface_mesh<CGAL::Surface_mesh<P>> : std::true_type {};

// Progress and cancellation of the mesher's oracle: the oracle counts its calls and reads the
// stop flag; the calling thread, while a worker thread meshes, reports the fraction estimated
// from the count and sets the flag when the callback returns false. (Called from the oracle,
// the callback could not stop a mesher that stops calling it: a parallel Mesh_3 refinement of
// the fandisk ran past a 600 s budget checked there.)
struct Oracle_progress
{
  double begin = 0, end = 1;
  double expected_calls = 1;
  std::atomic<std::size_t> calls{0};
  std::atomic<bool> stop{false};
  bool throw_on_stop = false;  // Surface_mesher has no stop hook: unwind with an exception

  void tick() { calls.fetch_add(1, std::memory_order_relaxed); }
  double fraction() const
  {
    return begin + (end - begin) * (std::min)(0.99, double(calls.load(std::memory_order_relaxed)) / expected_calls);
  }
};

// Runs `mesh` in a worker thread with the calling thread's CGAL default random generator
// (thread-local in CGAL), calling `callback` from the calling thread every 50 ms meanwhile.
template <class Mesh>
void run_mesher_watched(const Mesh& mesh, const Callback& callback, Oracle_progress& progress)
{
  CGAL::Random random = CGAL::get_default_random();
  auto done = std::async(std::launch::async, [&] {
    CGAL::get_default_random() = random;
    mesh();
    random = CGAL::get_default_random();
  });
  while (done.wait_for(std::chrono::milliseconds(50)) != std::future_status::ready)
    if (callback && !progress.stop.load() && !callback(progress.fraction())) progress.stop.store(true);
  done.get();  // rethrows what the mesher did not catch
  CGAL::get_default_random() = random;
}

// The number of vertices a mesher places on the zero set of f over `area`: facets of
// circumradius r = min(R, sqrt(2 d / kappa)) (a chord at distance d of a circle of curvature
// kappa), kappa the largest curvature of the zero set over R / 4 (normals by f's gradient), at
// 64 samples spread along their order, about 3.5 r^2 of surface per vertex. Within 0.55-1.4 x
// of Mesh_3's and Surface_mesher's counts on 20k-100k samples of seven shapes (the old rule,
// area over (6 d)^2, was 10-100 x too many and the bar stood still while the mesher ran).
// About 2800 calls of f, before the mesher's are counted.
template <class Function>
double expected_mesh_vertices(const Function& f, double radius, double distance, double area)
{
  const PSS_sample_set_3& S = f.samples();
  const std::size_t N = S.size(), M = (std::min<std::size_t>)(N, 64);
  const double delta = radius / 4;
  double sum = 0;
  std::size_t count = 0;
  for (std::size_t k = 0; k < M; ++k) {
    Vector3 x = S.point(k * N / M);
    for (int it = 0; it < 2; ++it) x -= f.value(x) * f.unit_normal(x);  // onto the zero set
    const Vector3 n = f.unit_normal(x);
    if (!x.allFinite() || !n.allFinite()) continue;
    Vector3 a, b;
    tangent_frame(n, a, b);
    double kappa = 0;
    for (const Vector3& u : {a, b}) {
      const Vector3 dn = f.unit_normal(x + delta * u) - f.unit_normal(x - delta * u);
      if (dn.allFinite()) kappa = (std::max)(kappa, dn.norm() / (2 * delta));
    }
    sum += (std::max)(1 / (radius * radius), kappa / (2 * distance));
    ++count;
  }
  const double per_area = count ? sum / double(count) : 1 / (radius * radius);
  return (std::max)(100.0, area * per_area / 3.5);
}

struct Cancelled_in_oracle {};

// The function handed to the meshers: Epick points, counting, cancellation.
template <class Function>
struct Oracle_function
{
  Function f;
  std::shared_ptr<Oracle_progress> progress;
  using FT = double;
  double operator()(const Epick::Point_3& p) const
  {
    const Vector3 x(p.x(), p.y(), p.z());
    progress->tick();
    if (progress->stop.load(std::memory_order_relaxed)) {
      if (progress->throw_on_stop) throw Cancelled_in_oracle();
      return (std::max)(f.far_field(x), f.distance_to_data(x) - f.closing_distance());  // cheap: Mesh_3 only finishes its step
    }
    return f.value(x);
  }
};

template <class NP>
struct Criteria_values
{
  double angle, radius, distance, error, trim_factor, data_radius_factor;
  Mesher mesher;
  Mesh_topology topology;
  Reconstruction_report* report;
  unsigned int seed;
  bool has_seed;
  Callback callback;

  explicit Criteria_values(const NP& np)
  {
    using CGAL::parameters::choose_parameter;
    using CGAL::parameters::get_parameter;
    angle = choose_parameter(get_parameter(np, CGAL::internal_np::nlpss_facet_angle), 25.0);
    radius = choose_parameter(get_parameter(np, CGAL::internal_np::nlpss_facet_radius), 4.0);
    // Distance 0.1 s: with the Hermite blend of the interpolated evaluation, the faces at
    // 0.12 s were 1.00-1.10 x the filtered samples' RMS to the truth (50k, sigma 0.5 %,
    // Mesh_3; the blob, with the fewest vertices, at 1.10 x), at 0.1 s 0.95-1.05 x with fewer
    // vertices than the previous blend had at 0.12 s (doc/benchmarks.md, twenty-third run).
    // Before: 0.2, 0.15 and 0.12 s, each time the filter had become more accurate than the
    // mesh. The tolerance far below the noise of the zero set: distance / 5 against / 20 took
    // 15 % fewer oracle calls at the same face RMS.
    distance = choose_parameter(get_parameter(np, CGAL::internal_np::nlpss_facet_distance), 0.1);
    error = choose_parameter(get_parameter(np, CGAL::internal_np::nlpss_error_bound), distance / 5);
    trim_factor = choose_parameter(get_parameter(np, CGAL::internal_np::nlpss_trim_factor), 0.5);
    data_radius_factor = choose_parameter(get_parameter(np, CGAL::internal_np::nlpss_data_radius_factor), 2.0);
#if CGAL_NLPSS_HAS_SURFACE_MESHER
    mesher = choose_parameter(get_parameter(np, CGAL::internal_np::nlpss_mesher), Mesher::surface_mesher);
#else
    mesher = Mesher::mesh_3;
#endif
    topology = choose_parameter(get_parameter(np, CGAL::internal_np::nlpss_topology), Mesh_topology::manifold_with_boundary);
    report = choose_parameter(get_parameter(np, CGAL::internal_np::nlpss_report), static_cast<Reconstruction_report*>(nullptr));
    const int s = choose_parameter(get_parameter(np, CGAL::internal_np::random_seed), -1);
    has_seed = s >= 0;
    seed = has_seed ? unsigned(s) : 0u;
    callback = choose_parameter(get_parameter(np, CGAL::internal_np::callback), Callback());
  }
};

using Seconds = std::chrono::duration<double>;
inline double since(std::chrono::steady_clock::time_point t0)
{
  return Seconds(std::chrono::steady_clock::now() - t0).count();
}

// Meshes `f` into `out`; see `point_set_surface_reconstruction_delaunay()`.
template <class Function, class PolygonMesh, class NP>
bool mesh_implicit_function(const Function& f, PolygonMesh& out, const NP& np, double progress_begin,
                            Reconstruction_report& rep)
{
  using K = Epick;
  using Point = K::Point_3;
  using Tmp_mesh = CGAL::Surface_mesh<Point>;
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;

  const Criteria_values<NP> cv(np);
  const double s = f.samples().average_spacing();
  rep.spacing = s;
  rep.t0 = f.t0();
  rep.mesher = cv.mesher;
  rep.angle_bound = cv.angle;
  rep.radius_bound = cv.radius * s;
  rep.distance_bound = cv.distance * s;
  rep.error_bound = cv.error * s;
  rep.trim_distance = cv.trim_factor > 0 ? (std::max)(cv.trim_factor * f.t0(), 2 * s) : 0;

  // Oracle with progress: the expected calls, from the vertices expected on the area (about
  // 1.2 s^2 per sample) at the curvature of f (see expected_mesh_vertices()) and about 75 calls
  // per vertex for Surface_mesher, 95 for Mesh_3 (measured with the intersections from values,
  // 50k-100k samples, closed shapes; an open surface's closing far from the data costs up to 10
  // times more calls, and the bar then waits at 99 %).
  auto progress = std::make_shared<Oracle_progress>();
  progress->begin = progress_begin;
  progress->end = progress_begin + 0.9 * (1 - progress_begin);
  const double area = 1.2 * s * s * double(f.samples().size());
  rep.expected_vertices = expected_mesh_vertices(f, rep.radius_bound, rep.distance_bound, area);
  progress->expected_calls = rep.expected_vertices * (cv.mesher == Mesher::mesh_3 ? 95.0 : 75.0);
  f.reset_number_of_evaluations();
  Oracle_function<Function> oracle{f, progress};

  // In double precision, not through the kernel's FT (float data would round them).
  const Point inner(f.inner_point().x(), f.inner_point().y(), f.inner_point().z());
  const Vector3 centre = f.bounding_sphere_center();
  const Point bc(centre.x(), centre.y(), centre.z());
  const double bR = std::sqrt(f.bounding_sphere_squared_radius());

  Tmp_mesh tmp;
  const auto t_mesh = std::chrono::steady_clock::now();
  std::string failure;  // CGAL's message if a mesher stopped with an error
#if !CGAL_NLPSS_HAS_SURFACE_MESHER
  if (cv.mesher == Mesher::surface_mesher) {
    rep.message = "Surface_mesher is not available with this CGAL version";
    return false;
  }
#endif
  if (cv.has_seed) CGAL::get_default_random() = CGAL::Random(cv.seed);
  const auto mesh = [&] {
    try {
      if (cv.mesher == Mesher::surface_mesher) {
#if CGAL_NLPSS_HAS_SURFACE_MESHER
        progress->throw_on_stop = true;
        using Tr = Surface_mesher_triangulation_3<K>;
        using C2T3 = CGAL::Surface_mesh_complex_2_in_triangulation_3<Tr>;
        Tr tr;
        C2T3 c2t3(tr);
        // As Poisson: centred at the inner point (Implicit_surface_3 requires f(centre) < 0),
        // enclosing the function's bounding sphere.
        const double R = std::sqrt(CGAL::squared_distance(inner, bc)) + bR;
        const K::Sphere_3 sm_sphere(inner, R * R);
        const std::size_t nv = surface_mesher_make_mesh(c2t3, oracle, sm_sphere, rep.error_bound, cv.angle,
                                                        rep.radius_bound, rep.distance_bound, rep.error_bound,
                                                        cv.topology, 20);
        if (nv > 0) surface_mesher_output(c2t3, tmp);
#endif
      } else {
        using Types = Mesh_3_types<K, CGAL::Parallel_if_available_tag>;
        const CGAL::Bbox_3 box(bc.x() - bR, bc.y() - bR, bc.z() - bR, bc.x() + bR, bc.y() + bR, bc.z() + bR);
        const double half_diag = bR * std::sqrt(3.0);
        std::function<double(const Point&)> fn = oracle;
        // Mesh_3 refines only the components its initial points are on, and its own segments
        // from the box centre can all end on a small component near the centre (a thin part of
        // a noisy scan, whose sides' samples interpenetrate). Seeds: segments across the data,
        // +-max(3 s, t0 / 3) along the normals of 64 samples spread along the spatial order.
        std::vector<K::Segment_3> seeds;
        const PSS_sample_set_3& S = f.samples();
        const double half = (std::max)(3 * s, f.t0() / 3);
        const std::size_t count = (std::min<std::size_t>)(64, S.size());
        for (std::size_t k = 0; k < count; ++k) {
          const std::size_t i = S.spatial_order()[(k * S.size()) / count];
          const Vector3 a = S.point(i) - half * S.normal(i), b = S.point(i) + half * S.normal(i);
          seeds.emplace_back(Point(a.x(), a.y(), a.z()), Point(b.x(), b.y(), b.z()));
        }
        auto domain = make_implicit_mesh_domain<typename Types::Domain>(fn, box, rep.error_bound / half_diag, std::move(seeds));
        const auto criteria = make_facet_criteria<typename Types::Criteria>(cv.angle, rep.radius_bound, rep.distance_bound,
                                                                         rep.error_bound);
        const auto c3t3 = make_surface_mesh_3<typename Types::C3T3>(domain, criteria, cv.topology, &progress->stop);
        if (!progress->stop.load()) mesh_3_output(c3t3, tmp);
      }
    } catch (const Cancelled_in_oracle&) {
    } catch (const CGAL::Failure_exception& e) {
      // Both CGAL meshers can stop with an error that no input check foresees: a refinement
      // point that is already a vertex ("is already inserted on surface"), where the zero set is
      // not smooth. Measured with Mesh_3 on 50 000 noisy samples of the fandisk and of the
      // studded plane, on sheets of the old tangent-plane far field 0.57-1.0 away from the
      // data; the winding-number far field has no such sheets and both mesh (see
      // Point_set_surface_implicit_function_3). Mesh_3's manifold rule refines past the facet
      // criteria (see make_facet_criteria()), so a sharp zero set elsewhere can still stop it:
      // reported, not retried.
      failure = e.message().empty() ? e.what() : e.message();
    }
  };
  run_mesher_watched(mesh, cv.callback, *progress);
  rep.mesh_seconds = since(t_mesh);
  rep.evaluations = progress->calls.load();
  if (!failure.empty()) {
    rep.message = "the mesher failed (CGAL: " + failure + ")";
    return false;
  }
  if (progress->stop.load()) {
    rep.cancelled = true;
    rep.message = "cancelled by the callback";
    return false;
  }
  if (faces(tmp).empty()) {
    rep.message = "the mesher produced no facet";
    return false;
  }

  // Open-surface rule: remove faces whose centroid is farther than trim_distance from every sample.
  if (rep.trim_distance > 0) {
    std::vector<typename Tmp_mesh::Face_index> far;
    for (auto fc : faces(tmp)) {
      Vector3 c = Vector3::Zero();
      for (auto v : vertices_around_face(halfedge(fc, tmp), tmp)) {
        const Point& p = tmp.point(v);
        c += NLPSS::to_vector3(p);
      }
      c /= 3;
      if (f.distance_to_data(c) > rep.trim_distance) far.push_back(fc);
    }
    for (auto fc : far) CGAL::Euler::remove_face(halfedge(fc, tmp), tmp);
    rep.removed_faces = far.size();
    tmp.collect_garbage();
    if (faces(tmp).empty()) {
      rep.message = "every facet was farther than the trim distance from the data";
      return false;
    }
    // The border of the data: the clip along b = 0 (see Open_surface_border.h).
    const double R = (std::max)(rep.trim_distance, 4 * s);
    const PSS_sample_set_3& S = f.samples();
    rep.border_faces = clip_at_border(tmp, [&](const Vector3& x, const Vector3& n) {
      thread_local std::vector<Neighbor> nb;
      return border_value(S, R, x, n, nb);
    });
    tmp.collect_garbage();
    if (faces(tmp).empty()) {
      rep.message = "every facet was off the data";
      return false;
    }
  }

  // Orientation: faces along the gradient (outward), by a vote over up to 64 faces.
  {
    std::vector<typename Tmp_mesh::Face_index> fs(faces(tmp).begin(), faces(tmp).end());
    const std::size_t n = (std::min<std::size_t>)(64, fs.size());
    int vote = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const auto fc = fs[(k * fs.size()) / n];
      std::vector<Point> p;
      for (auto v : vertices_around_face(halfedge(fc, tmp), tmp)) p.push_back(tmp.point(v));
      const K::Vector_3 nf = CGAL::cross_product(p[1] - p[0], p[2] - p[0]);
      const Vector3 c((p[0].x() + p[1].x() + p[2].x()) / 3, (p[0].y() + p[1].y() + p[2].y()) / 3,
                      (p[0].z() + p[1].z() + p[2].z()) / 3);
      const Vector3 g = f.gradient(c);
      vote += (g.dot(Vector3(nf.x(), nf.y(), nf.z())) >= 0) ? 1 : -1;
    }
    if (vote < 0) {
      CGAL::Polygon_mesh_processing::reverse_face_orientations(tmp);
      rep.reoriented = true;
    }
  }

  // Vertex normals from the gradient (parallel when TBB is available).
  const auto t_normals = std::chrono::steady_clock::now();
  std::vector<typename Tmp_mesh::Vertex_index> vs(vertices(tmp).begin(), vertices(tmp).end());
  std::vector<Vector3> normals(vs.size());
  parallel_for<CGAL::Parallel_if_available_tag>(vs.size(), [&](std::size_t i) {
    const Point& p = tmp.point(vs[i]);
    normals[i] = f.unit_normal(NLPSS::to_vector3(p));
  });
  rep.normal_seconds = since(t_normals);

  // Copy into the user's face graph, with the normals.
  using Out_vpm = typename boost::property_map<PolygonMesh, CGAL::vertex_point_t>::type;
  using Out_point = typename boost::property_traits<Out_vpm>::value_type;
  using Out_vector = typename CGAL::Kernel_traits<Out_point>::Kernel::Vector_3;
  using Out_vertex = typename boost::graph_traits<PolygonMesh>::vertex_descriptor;
  std::vector<std::pair<typename Tmp_mesh::Vertex_index, Out_vertex>> v2v;
  v2v.reserve(vs.size());
  CGAL::copy_face_graph(tmp, out, CGAL::parameters::vertex_to_vertex_output_iterator(std::back_inserter(v2v)));
  std::vector<std::size_t> index_of(tmp.number_of_vertices() + 1, 0);
  for (std::size_t i = 0; i < vs.size(); ++i) index_of[std::size_t(vs[i])] = i;
  auto put_normals = [&](auto map) {
    for (const auto& st : v2v) {
      const Vector3& n = normals[index_of[std::size_t(st.first)]];
      put(map, st.second, Out_vector(n.x(), n.y(), n.z()));
    }
  };
  using Given_normal_map = decltype(get_parameter(np, CGAL::internal_np::vertex_normal_map));
  if constexpr (!std::is_same<Given_normal_map, CGAL::internal_np::Param_not_found>::value) {
    put_normals(get_parameter(np, CGAL::internal_np::vertex_normal_map));
  } else if constexpr (Is_surface_mesh<PolygonMesh>::value) {
    auto m = out.template add_property_map<Out_vertex, Out_vector>("v:normal", Out_vector(0, 0, 0)).first;
    put_normals(m);
  }

  rep.number_of_vertices = vs.size();
  rep.number_of_faces = tmp.number_of_faces();
  rep.closed = CGAL::is_closed(tmp);
  rep.success = true;
  if (cv.callback) cv.callback(1.0);
  if (rep.removed_faces > 0)
    rep.message = std::to_string(rep.removed_faces) + " faces farther than " + std::to_string(rep.trim_distance) +
                  " from every sample removed (open surface)";
  if (rep.border_faces > 0)
    rep.message += std::string(rep.message.empty() ? "" : "; ") + std::to_string(rep.border_faces) +
                   " faces cut or removed along the border of the data";
  return true;
}

template <class NP>
Reconstruction_report* report_pointer(const NP& np)
{
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  return choose_parameter(get_parameter(np, CGAL::internal_np::nlpss_report), static_cast<Reconstruction_report*>(nullptr));
}

} // namespace internal
} // namespace NLPSS

/*!
\ingroup PkgNLPSSRef

\brief Meshes the zero level of a point set surface of this package (any local model,
`Non_local_point_set_surface_3`, or an already built `Point_set_surface_implicit_function_3`)
into `out`, as `poisson_surface_reconstruction_delaunay()` does for Poisson.

Steps:
1. wrap the surface in `Point_set_surface_implicit_function_3` (unless it already is one);
2. mesh with the chosen mesher (`NLPSS::parameters::mesher`):
   - Surface_mesher: `Implicit_surface_3` on a sphere centred at `get_inner_point()`
     enclosing `bounding_sphere()`, `Surface_mesh_default_criteria_3(angle, radius * s,
     distance * s)`, intersection tolerance `error_bound * s`, 20 initial points;
   - Mesh_3: `Labeled_mesh_domain_3::create_implicit_mesh_domain` on the bounding box of
     `bounding_sphere()`, facet criteria only, no perturbation or exudation, the parallel
     triangulation when TBB is available (the function is then called from all threads);
   - both find where a Voronoi edge crosses the surface from the values of f (regula falsi
     with a bisection safeguard, to the tolerance of CGAL's bisection on the sign of f), with
     the values at the edge's ends cached: about a third of the evaluations of CGAL's own
     oracles (see `NLPSS/internal/Implicit_surface_mesh_domain_3.h`);
3. open surfaces, where the zero set continues past the data until the far field closes it:
   remove every face whose centroid is farther than `D = max(kappa t0, 2 s)` from every
   sample (`kappa = trim_factor`, 0.5 by default; `s` the average spacing), then cut the
   surface along the border of the data, `b(x) = 0` with
   `b(x) = |mean tangential offset of the samples within R| / R - 4 / (3 pi)`,
   `R = max(D, 4 s)`, linear along the edges: positive where the samples lie on one side of
   x more than at a straight border (the centroid of a half-disc). Holes narrower than about
   `0.6 R` are not one-sided enough and stay closed. Both counts are reported;
4. orient the faces along the gradient of f (outward), by a vote over 64 faces;
5. compute the vertex normals from the gradient of f; they are written into the
   `vertex_normal_map` named parameter if given, else, for `CGAL::Surface_mesh`, into a new
   property map `"v:normal"`;
6. copy into `out` with `copy_face_graph()` (any `MutableFaceGraph`).

<b>Progress and cancellation.</b> The meshers report no progress; they run in a worker
thread while the callback (named parameter `callback`) is called from the calling thread every
50 ms with an estimate from the number of oracle calls, capped at 99% of the meshing phase.
Returning false stops: Surface_mesher by an exception thrown from its next oracle call and
caught here (the partial mesh is discarded); Mesh_3 through its stop flag (CGAL 5.5; checked
between refinement steps; the oracle then returns the cheap far field until Mesh_3 returns).
Either way the function returns false and the report says `cancelled`.

\return true on success (a non-empty mesh was written).

\cgalNamedParamsBegin
 the parameters of `NLPSS::parameters` (facet_angle 25, facet_radius 4 s, facet_distance
 0.1 s, error_bound facet_distance/5 s, trim_factor 0.5, data_radius_factor 2, mesher,
 topology `manifold_with_boundary`, report), and CGAL's `callback`, `random_seed` (seeds
 `CGAL::get_default_random()` used by Surface_mesher's seed search; Mesh_3 is seeded by its
 domain), `vertex_normal_map`.
\cgalNamedParamsEnd
*/
template <class SurfaceOrFunction, class PolygonMesh, class NamedParameters = parameters::Default_named_parameters>
bool point_set_surface_reconstruction_delaunay(const SurfaceOrFunction& surface, PolygonMesh& out,
                                               const NamedParameters& np = parameters::default_values())
{
  NLPSS::Reconstruction_report local;
  NLPSS::Reconstruction_report* rp = NLPSS::internal::report_pointer(np);
  NLPSS::Reconstruction_report& rep = rp ? *rp : local;
  rep = NLPSS::Reconstruction_report();
  if constexpr (NLPSS::internal::Is_psif<SurfaceOrFunction>::value) {
    return NLPSS::internal::mesh_implicit_function(surface, out, np, 0.0, rep);
  } else {
    const NLPSS::internal::Criteria_values<NamedParameters> cv(np);
    const Point_set_surface_implicit_function_3<SurfaceOrFunction> f(surface, cv.data_radius_factor);
    return NLPSS::internal::mesh_implicit_function(f, out, np, 0.0, rep);
  }
}

/*!
\ingroup PkgNLPSSRef

\brief Reconstructs a surface mesh from oriented points with the non-local point set
surface, mirroring `poisson_surface_reconstruction_delaunay()`: builds
`Non_local_point_set_surface_3<K>` with `nlpss_parameters` (progress of the construction to
the callback's first 40%), then meshes as `point_set_surface_reconstruction_delaunay()`.
Every oracle call of the mesher evaluates f_NL: the default parameters,
`NLPSS::Parameters::for_meshing()`, select `NLPSS::Evaluation::interpolated` (one
nearest-neighbour search per call: meshing 50 000 samples with Mesh_3 takes about the time of
Poisson's whole reconstruction; see the user manual, "Fast Evaluation for Meshing").
`NLPSS::Evaluation::exact` is a non-local sum per call (25 minutes of meshing for 25 000
samples on two cores).

\tparam PointRange a model of `ConstRange`.
\tparam PolygonMesh a model of `MutableFaceGraph` (tested: `Surface_mesh`, `Polyhedron_3`).
\param points the oriented samples.
\param out the output mesh; the reconstruction is added to it.
\param np `point_map`, `normal_map` (required), `geom_traits`, `callback`,
`NLPSS::parameters::reorient_normals()` (as for `PSS_sample_set_3`), and the named
parameters of `point_set_surface_reconstruction_delaunay()`.
\param nlpss_parameters the parameters of the non-local point set surface (default
`NLPSS::Parameters::for_meshing()`).
\return false if the construction or the meshing failed or was cancelled.
\throws NLPSS::Invalid_point_set, NLPSS::Invalid_parameter on invalid input.
*/
template <class PointRange, class PolygonMesh, class NamedParameters = parameters::Default_named_parameters>
bool nlpss_surface_reconstruction_delaunay(const PointRange& points, PolygonMesh& out,
                                           const NamedParameters& np = parameters::default_values(),
                                           const NLPSS::Parameters& nlpss_parameters = NLPSS::Parameters::for_meshing())
{
  using NP_helper = Point_set_processing_3_np_helper<PointRange, NamedParameters>;
  using GT = typename NP_helper::Geom_traits;
  using Surface = Non_local_point_set_surface_3<GT>;
  NLPSS::Reconstruction_report local;
  NLPSS::Reconstruction_report* rp = NLPSS::internal::report_pointer(np);
  NLPSS::Reconstruction_report& rep = rp ? *rp : local;
  rep = NLPSS::Reconstruction_report();
  const NLPSS::internal::Criteria_values<NamedParameters> cv(np);
  const auto t_build = std::chrono::steady_clock::now();
  auto samples = std::make_shared<const PSS_sample_set_3>(points, np);
  try {
    const Surface surface(samples, nlpss_parameters, NLPSS::internal::sub_callback(cv.callback, 0, 0.35));
    const Point_set_surface_implicit_function_3<Surface> f(surface, cv.data_radius_factor);
    const double build = NLPSS::internal::since(t_build);
    if (cv.callback && !cv.callback(0.4)) {
      rep.cancelled = true;
      rep.message = "cancelled by the callback";
      return false;
    }
    const bool ok = NLPSS::internal::mesh_implicit_function(f, out, np, 0.4, rep);
    rep.build_seconds = build;
    return ok;
  } catch (const NLPSS::Operation_cancelled&) {
    rep.cancelled = true;
    rep.message = "cancelled by the callback";
    return false;
  }
}

/*!
\ingroup PkgNLPSSRef
The Mesh_3 variant of `nlpss_surface_reconstruction_delaunay()` (parallel meshing when TBB
is available): the same with `NLPSS::parameters::mesher(NLPSS::Mesher::mesh_3)`.
*/
template <class PointRange, class PolygonMesh, class NamedParameters = parameters::Default_named_parameters>
bool nlpss_surface_reconstruction_mesh_3(const PointRange& points, PolygonMesh& out,
                                         const NamedParameters& np = parameters::default_values(),
                                         const NLPSS::Parameters& nlpss_parameters = NLPSS::Parameters::for_meshing())
{
  const Named_function_parameters<NLPSS::Mesher, internal_np::nlpss_mesher_t, NamedParameters> np2(
      NLPSS::Mesher::mesh_3, np);
  return nlpss_surface_reconstruction_delaunay(points, out, np2, nlpss_parameters);
}

} // namespace CGAL

#endif // CGAL_NLPSS_SURFACE_RECONSTRUCTION_DELAUNAY_H
