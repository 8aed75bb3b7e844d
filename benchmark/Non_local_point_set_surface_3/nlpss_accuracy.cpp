// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Accuracy against the true surface of one case (shape, N, sigma, sampling), for NLPSS and
// the methods it is compared with, each local method at its best parameters from a sweep.
//   nlpss_accuracy SHAPE N SIGMA_PERCENT [key=value ...]
// SHAPE: a shape of nlpss_test_shapes.h, or mesh:PATH (a triangle mesh read by CGAL, the true
// surface; missing file: message on stderr and exit code 3).
// Output: lines starting with '#' are comments; every other line is CSV with the columns
//   case,method,role,params,rms,p95,normal_deg,seconds,rms_edges
// After every row of a method run the comment `# peak_kib,METHOD,PARAMS,KIB`: the process's
// peak resident memory during that run without the ground truth (Linux; the truth's AABB tree
// is built for the first evaluation, and its share is not counted), 0 where not measured;
// then, with noise, `# stray_pc,METHOD,PARAMS,PERCENT`: the share of the output samples
// farther than 6 sigma (key stray=K: K sigma) from the clean point they were drawn at (moved
// onto another part).
// role: input (the noisy samples), sweep (one setting of a sweep), best (the best sweep
// setting by RMS, or the single run of a method without sweep). Distances are absolute (the
// case name gives the bbox diagonal); normal_deg is the mean unoriented angle between the
// output normals and the normal of the true surface at the closest point; seconds is the wall
// time of the method (construction included), not of the evaluation; rms_edges (facade only,
// empty otherwise) is the RMS over the input samples within 0.2 window widths of a window's
// outline in the wall's plane (the sharp edges and the recess walls).
// Keys:
//   methods=LIST   comma separated, from nlpss,paper,spss,imls,apss,rimls,hpss,jet,bilateral,
//                  twostep,pcl,nlbest, spss_auto,imls_auto,apss_auto,rimls_auto,hpss_auto
//                  (default: all but the _auto ones; those: the local model at the scale
//                  select_local_scale() chooses, role "auto"). nlpss: the defaults (or the NLPSS keys below);
//                  paper: NLPSS::Parameters::paper() with the indexed sum; twostep: the paper's
//                  Fig. 7 baseline, non-local point denoising (the nlpss run) followed by APSS
//                  over the denoised points; pcl: pcl::MovingLeastSquares (only when built
//                  with PCL, otherwise a comment line says it was skipped); nlbest: NLPSS at
//                  the best of a t0 sweep (nl_t0=LIST, default 9,12,15,22 spacings).
//   scales=LIST    local model scales in spacings (default 2,4,6,8,12)
//   two_scales=LIST  APSS scales of the two-step baseline (default 2,3,4,6)
//   pcl_r=LIST pcl_order=O  PCL MLS search radii in spacings (default 4,6,9,14), polynomial
//                  order (default 2); normals: those of the fitted polynomial
//   jet_k=LIST jet_iter=I          CGAL::jet_smooth_point_set, k sweep, iterations 1..I
//                                  (default 12,24,48 and 2); normals: jet (18 neighbours)
//                                  re-estimated on the smoothed points
//   bil_k=LIST bil_iter=I sharpness=DEG   CGAL::bilateral_smooth_point_set, k sweep,
//                                  iterations 1..I (default 12,24,48, 3, 25); its normals
//   density=R      non-uniform sampling, density R:1 along x (default 1: uniform)
//   threads=T      TBB threads (default: all)
//   edge_zone=W    facade: rms_edges over the samples within W (window widths) of a window edge
//                  (default 0.2)
//   eval=0         no ground-truth evaluation (throughput and memory runs; metrics are 0)
//   seed=S exact_normals=1
//   pca_normals=K jet_normals=K   the input's normals re-estimated over K neighbours (PCA or
//                  jet; default: jet over 18), oriented like the truth's
//   refine_normals=T  research (doc/benchmarks.md, twenty-ninth run): the input's normals then
//                  replaced by those of APSS at T spacings at each sample's projection
//   renormal=P     research (twenty-ninth run): P times, the input's normals replaced by the
//                  NLPSS result normals (defaults, one pass) at the samples, before the methods run
//   NLPSS keys (method nlpss): paper=1 (start from paper()) t0 t1 l n hf h alpha
//                  est=disp|centre orient=grad|st two=H2FACTOR exact=0|1 sum=exact|indexed|clustered
//                  K tail dim loo=0|1 cell=C (coarse cell in spacings; 0: S_t0 over the samples)
//                  excl=L diag=1 tf=T (fallback scale in spacings; default automatic)
//                  passes=P (Parameters::passes)
//   holdout=K      after every NLPSS run (nlpss, nlbest): a hold-out score for choosing t0
//                  (research, doc/benchmarks.md ninth run). The operator is built on the
//                  samples i % K != 3 at the run's absolute t0 and t1, with their normals
//                  re-estimated on them alone (jet, 18 neighbours; unless exact_normals=1),
//                  and every held-out sample is projected onto it. Comment line
//                  `# holdout,NAME,t0=..,score_fine=..,score_result=..,truth=..,score_plane=..,
//                  fine_q50=..,fine_q90=..,fine_q99=..`: the RMS of the held-out samples'
//                  residuals along the fine surface's normal at their projection and along
//                  the projection's normal (the result surface's), the RMS distance of their
//                  projections to the truth (its ground truth is then built before the first
//                  run, whose peak memory includes it), the RMS distance to the plane of the
//                  16 nearest results of the fitting set, and quantiles of |residual| along
//                  the fine normal.
#include <CGAL/APSS_surface_3.h>
#include <CGAL/HPSS_surface_3.h>
#include <CGAL/IMLS_surface_3.h>
#include <CGAL/Non_local_point_set_surface_3.h>
#include <CGAL/RIMLS_surface_3.h>
#include <CGAL/SPSS_surface_3.h>
#include <CGAL/point_set_surface_projection.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/bilateral_smooth_point_set.h>
#include <CGAL/jet_estimate_normals.h>
#include <CGAL/jet_smooth_point_set.h>
#include <CGAL/pca_estimate_normals.h>
#include <nlpss_test_shapes.h>
#include "pcl_mls.h"

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/global_control.h>
#endif

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>

using namespace nlpss_test;
using CGAL::NLPSS::Length;

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string fmt(const char* f, double x)
{
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}


std::vector<double> number_list(const std::string& s)
{
  std::vector<double> v;
  std::stringstream in(s);
  std::string x;
  while (std::getline(in, x, ',')) if (!x.empty()) v.push_back(std::stod(x));
  return v;
}

struct Metrics { double rms = 0, p95 = 0, normal_deg = 0, rms_edges = -1, stray_pc = -1; };

// The clean points the samples were drawn at, and the distance from its clean point beyond
// which an output sample counts as stray (6 sigma: a correct filter leaves a sample's
// tangential noise, beyond 6 sigma in 1.5e-8 of the samples). A sample moved onto another
// part of the surface (the far side of a thin part that a coarse surface merged) is near the
// truth, so the RMS does not see it; the distribution of the output does.
std::vector<Point> origins;
double stray_radius = 0;

// The facade's edge zone: the input samples within 0.2 window widths (in the wall's plane) of
// a window's outline, recess walls included (empty mask for the other shapes).
std::vector<char> edge_zone;

// Distances and normal angles of the output points to the true surface (parallel queries).
Metrics evaluate(const Ground_truth* gt, const Point_list& pts)
{
  Metrics r;
  if (!gt) return r;
  std::vector<double> d(pts.size()), a(pts.size());
  CGAL::NLPSS::internal::parallel_for<CGAL::Parallel_tag>(pts.size(), [&](std::size_t i) {
    const auto dn = gt->distance_and_normal(pts[i].first);
    d[i] = dn.first;
    const double l = std::sqrt(pts[i].second.squared_length());
    const double c = l > 0 ? std::abs(pts[i].second * dn.second) / l : 0.0;
    a[i] = std::acos((std::min)(1.0, c)) * 180 / M_PI;
  });
  double s = 0, sa = 0, se = 0;
  std::size_t ne = 0;
  const bool zone = edge_zone.size() == d.size();
  for (std::size_t i = 0; i < d.size(); ++i) {
    s += d[i] * d[i]; sa += a[i];
    if (zone && edge_zone[i]) { se += d[i] * d[i]; ++ne; }
  }
  r.rms = std::sqrt(s / d.size());
  if (ne) r.rms_edges = std::sqrt(se / ne);
  r.normal_deg = sa / d.size();
  if (origins.size() == pts.size() && stray_radius > 0) {
    std::size_t stray = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) stray += CGAL::squared_distance(pts[i].first, origins[i]) > stray_radius * stray_radius;
    r.stray_pc = 100.0 * double(stray) / double(pts.size());
  }
  std::sort(d.begin(), d.end());
  r.p95 = d[std::size_t(0.95 * (d.size() - 1))];
  return r;
}

struct Row { std::string method, params; Metrics m; double seconds; long peak_kib = 0; };

// A field of /proc/self/status in KiB (VmRSS, VmHWM), 0 where not available.
long status_kib(const char* field)
{
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::string key = std::string(field) + ":";
  while (std::getline(in, line))
    if (line.rfind(key, 0) == 0) return std::atol(line.c_str() + key.size());
  return 0;
}

// The peak resident memory of a run: the kernel's high-water mark is reset to the current
// size at the start (clear_refs 5), read at the end; `excluded_kib` (the ground truth, built
// before the run) is subtracted.
class Peak_meter
{
public:
  explicit Peak_meter(long excluded_kib = 0) : m_excluded(excluded_kib)
  {
    std::ofstream reset("/proc/self/clear_refs");
    reset << "5";
    reset.close();
    m_ok = bool(reset);
  }
  long peak_kib() const { return m_ok ? (std::max)(0L, status_kib("VmHWM") - m_excluded) : 0; }

private:
  long m_excluded;
  bool m_ok = false;
};

struct Report
{
  std::string case_name;
  void line(const std::string& role, const Row& r) const
  {
    std::printf("%s,%s,%s,%s,%.6g,%.6g,%.4g,%.4g,%s\n", case_name.c_str(), r.method.c_str(), role.c_str(), r.params.c_str(),
                r.m.rms, r.m.p95, r.m.normal_deg, r.seconds, r.m.rms_edges < 0 ? "" : fmt("%.6g", r.m.rms_edges).c_str());
    if (role != "input") std::printf("# peak_kib,%s,%s,%ld\n", r.method.c_str(), r.params.c_str(), r.peak_kib);
    if (r.m.stray_pc >= 0) std::printf("# stray_pc,%s,%s,%.4g\n", r.method.c_str(), r.params.c_str(), r.m.stray_pc);
    std::fflush(stdout);
  }
  // Prints the sweep lines, then the best by RMS.
  void sweep(const std::vector<Row>& rows) const
  {
    if (rows.empty()) return;
    std::size_t b = 0;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      line("sweep", rows[i]);
      if (rows[i].m.rms < rows[b].m.rms) b = i;
    }
    line("best", rows[b]);
  }
};

} // namespace

static int run(int argc, char** argv)
{
  if (argc < 4) { std::fprintf(stderr, "usage: %s SHAPE|mesh:PATH N SIGMA_PERCENT [key=value ...]\n", argv[0]); return 2; }
  const std::string shape = argv[1];
  const std::size_t N = std::stoul(argv[2]);
  const double sigma_pc = std::stod(argv[3]);
  if (N == 0 || !std::isfinite(sigma_pc) || sigma_pc < 0) {
    std::fprintf(stderr, "N must be positive and SIGMA_PERCENT finite and >= 0\n");
    return 2;
  }
  std::map<std::string, std::string> kv;
  for (int i = 4; i < argc; ++i) {
    std::string a = argv[i];
    const auto e = a.find('=');
    if (e == std::string::npos) { std::fprintf(stderr, "bad argument %s (expected key=value)\n", a.c_str()); return 2; }
    kv[a.substr(0, e)] = a.substr(e + 1);
  }
  auto num = [&](const char* k, double d) { return kv.count(k) ? std::stod(kv[k]) : d; };
  auto list = [&](const char* k, const char* d) { return number_list(kv.count(k) ? kv[k] : d); };
  std::set<std::string> methods;
  {
    std::stringstream in(kv.count("methods") ? kv["methods"] : "nlpss,paper,spss,imls,apss,rimls,hpss,jet,bilateral,twostep,pcl,nlbest");
    std::string m;
    const std::set<std::string> known = {"nlpss", "paper", "spss", "imls", "apss", "rimls", "hpss", "jet", "bilateral",
                                         "twostep", "pcl", "nlbest", "spss_auto", "imls_auto", "apss_auto",
                                         "rimls_auto", "hpss_auto"};
    while (std::getline(in, m, ','))
      if (!m.empty()) {
        if (!known.count(m)) { std::fprintf(stderr, "unknown method %s\n", m.c_str()); return 2; }
        methods.insert(m);
      }
  }
#ifdef CGAL_LINKED_WITH_TBB
  std::unique_ptr<tbb::global_control> threads;
  if (kv.count("threads"))
    threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, std::size_t(num("threads", 1)));
#endif

  Mesh mesh;
  if (shape.rfind("mesh:", 0) == 0) {
    if (!load_mesh(shape.substr(5), mesh)) {
      std::fprintf(stderr, "cannot read the mesh %s: case skipped\n", shape.substr(5).c_str());
      return 3;
    }
  } else {
    mesh = make_shape(shape);
  }
  const double diag = bbox_diagonal(mesh), density = num("density", 1);
  Point_list pts = sample(mesh, N, sigma_pc / 100 * diag, std::uint64_t(num("seed", 1)),
                          kv.count("exact_normals") ? Normals::exact : Normals::estimated, density, &origins);
  if (kv.count("pca_normals") || kv.count("jet_normals")) {
    // The input's normals re-estimated (PCA or jet over K neighbours), oriented like the former.
    const bool pca = kv.count("pca_normals") > 0;
    const double k = num(pca ? "pca_normals" : "jet_normals", 18);
    if (!(k >= 6 && k < double(N) && k == std::floor(k)))
      throw CGAL::NLPSS::Invalid_parameter("pca_normals / jet_normals: K must be an integer in [6, N)");
    Point_list q = pts;
    if (pca) CGAL::pca_estimate_normals<CGAL::Parallel_tag>(q, unsigned(k), np());
    else CGAL::jet_estimate_normals<CGAL::Parallel_tag>(q, unsigned(k), np());
    for (std::size_t i = 0; i < q.size(); ++i)
      pts[i].second = q[i].second * pts[i].second < 0 ? -q[i].second : q[i].second;
  }
  if (kv.count("refine_normals")) {
    const auto S0 = std::make_shared<const CGAL::PSS_sample_set_3>(pts, np());
    Point_list q = pts;
    CGAL::project_onto_point_set_surface<CGAL::Parallel_tag>(q, CGAL::APSS_surface_3<K>(S0, Length::spacings(num("refine_normals", 9))), np());
    for (std::size_t i = 0; i < q.size(); ++i)
      pts[i].second = q[i].second * pts[i].second < 0 ? -q[i].second : q[i].second;
  }
  const double renormal = num("renormal", 0);
  if (!(renormal >= 0 && renormal <= 10 && renormal == std::floor(renormal)))
    throw CGAL::NLPSS::Invalid_parameter("renormal: P must be an integer in [0, 10]");
  for (int pass = 0; pass < int(renormal); ++pass) {
    const auto t_start = Clock::now();
    CGAL::NLPSS::Parameters one_pass;
    one_pass.passes = 1;
    const CGAL::Non_local_point_set_surface_3<K> nl0(std::make_shared<const CGAL::PSS_sample_set_3>(pts, np()), one_pass);
    CGAL::NLPSS::internal::parallel_for<CGAL::Parallel_tag>(N, [&](std::size_t i) {
      const auto r = nl0.project_sample(i);
      const Vector n(r.normal.x(), r.normal.y(), r.normal.z());
      pts[i].second = n * pts[i].second < 0 ? -n : n;
    });
    std::printf("# renormal pass %d: %.2f s\n", pass + 1, seconds_since(t_start));
  }
  stray_radius = num("stray", 6) * sigma_pc / 100 * diag;
  const auto samples = std::make_shared<const CGAL::PSS_sample_set_3>(pts, np());
  Report rep;
  rep.case_name = mesh.name + ";N=" + std::to_string(N) + ";sigma=" + fmt("%g", sigma_pc) +
                  (density > 1 ? ";density=" + fmt("%g", density) : std::string(";uniform"));
  // The ground truth (AABB tree) is built after NLPSS so that eval=0 runs measure NLPSS's
  // own peak memory; metrics of NLPSS are computed once it exists.
  std::unique_ptr<Ground_truth> gt;
  long truth_kib = 0;  // the resident memory the ground truth added
  auto truth = [&]() -> const Ground_truth* {
    if (num("eval", 1) == 0) return nullptr;
    if (!gt) {
      const long before = status_kib("VmRSS");
      gt = std::make_unique<Ground_truth>(mesh);
      truth_kib = status_kib("VmRSS") - before;
    }
    return gt.get();
  };
  std::printf("# %s: bbox diagonal %.6g, spacing %.6g, %s\n", rep.case_name.c_str(), diag, samples->average_spacing(),
              num("eval", 1) == 0 ? "no evaluation" : "distances absolute");
  if (mesh.name == "facade") {
    edge_zone.resize(N);
    for (std::size_t i = 0; i < N; ++i) edge_zone[i] = facade_edge_distance(pts[i].first) <= num("edge_zone", 0.2);
  }
  std::printf("case,method,role,params,rms,p95,normal_deg,seconds,rms_edges\n");

  // ---- NLPSS: whole-set filtering (project_sample of every sample) ----
  std::vector<Row> nl_rows;
  auto run_nlpss = [&](const char* name, const CGAL::NLPSS::Parameters& prm) {
    const Peak_meter meter(truth_kib);
    const auto t_start = Clock::now();
    CGAL::Non_local_point_set_surface_3<K> nl(samples, prm);
    const double build = seconds_since(t_start);
    const auto t_built = Clock::now();
    Point_list p = pts;
    CGAL::NLPSS::internal::parallel_for<CGAL::Parallel_tag>(N, [&](std::size_t i) {
      const auto r = nl.project_sample(i);
      p[i] = {Point(r.point.x(), r.point.y(), r.point.z()), Vector(r.normal.x(), r.normal.y(), r.normal.z())};
    });
    const double sum = seconds_since(t_built), total = seconds_since(t_start);
    std::size_t against = 0;  // n^t0 (which orients f) against the input's normal
    for (std::size_t i = 0; i < N; ++i)
      against += nl.base_normal(i).dot(CGAL::NLPSS::Vector3(pts[i].second.x(), pts[i].second.y(), pts[i].second.z())) < 0;
    std::printf("# %s: n^t0 points against the input's normal at %zu samples (%.3g %%)\n", name, against, 100.0 * against / N);
    std::printf("# %s: S_t0 over %zu (cells of %.3g s), t1 %.3g s over %zu of %zu, h %.4g, sample noise %.4g, patch noise %.4g, build %.2fs, sum %.2fs, %.1f projections/s\n", name,
                nl.coarse_surface().samples().size(), nl.coarse_cell_side() / samples->average_spacing(),
                nl.t1() / samples->average_spacing(), nl.fine_surface().samples().size(), N, nl.h(), nl.estimated_sample_noise(), nl.estimated_patch_noise(), build, sum, N / total);
    {
      const auto& sel = nl.fallback_scale_selection();
      std::string sc;
      for (const auto& x : sel.scores) sc += " " + fmt("%.3g", x.scale / samples->average_spacing()) + ":" + fmt("%.4g", x.cv_rms);
      std::vector<double> lam(N);
      for (std::size_t i = 0; i < N; ++i) lam[i] = nl.confidence(i);
      std::sort(lam.begin(), lam.end());
      std::printf("# %s: fallback t_f %.3g s (cv rms %.4g; scores%s); lambda 5/25/50/75/95 %% %.3g %.3g %.3g %.3g %.3g\n", name,
                  sel.scale / samples->average_spacing(), sel.prediction_rms, sc.c_str(), lam[N / 20], lam[N / 4], lam[N / 2],
                  lam[3 * N / 4], lam[19 * N / 20]);
    }
    if (kv.count("diag") && std::string(name) == "nlpss") {
      // Effective number of samples (sum w)^2 / sum w^2 and the share of weight beyond t0.
      double keff = 0, far = 0;
      const std::size_t step = (std::max<std::size_t>)(1, N / 100);
      int cnt = 0;
      for (std::size_t i = 0; i < N; i += step, ++cnt) {
        const auto w = nl.weights_of_sample(i);
        double s1 = 0, s2 = 0, sf = 0;
        for (std::size_t j = 0; j < N; ++j) {
          s1 += w[j]; s2 += w[j] * w[j];
          if ((samples->point(j) - samples->point(i)).norm() > nl.t0()) sf += w[j];
        }
        keff += s1 * s1 / s2; far += sf / s1;
      }
      std::printf("# weights: effective count %.1f, share beyond t0 %.3f\n", keff / cnt, far / cnt);
    }
    if (kv.count("holdout")) {
      const double kf = num("holdout", 10);
      if (!(kf >= 2)) throw CGAL::NLPSS::Invalid_parameter("holdout must be at least 2");
      const std::size_t Kf = std::size_t(kf);
      Point_list A, B;
      for (std::size_t i = 0; i < N; ++i) (i % Kf == 3 ? B : A).push_back(pts[i]);
      if (!kv.count("exact_normals")) {
        // The input's jet normals had the held-out samples among their neighbours.
        std::vector<Vector> before(A.size());
        for (std::size_t k = 0; k < A.size(); ++k) before[k] = A[k].second;
        CGAL::jet_estimate_normals<CGAL::Parallel_tag>(A, 18, np());
        for (std::size_t k = 0; k < A.size(); ++k)
          if (A[k].second * before[k] < 0) A[k].second = -A[k].second;
      }
      CGAL::NLPSS::Parameters pa = prm;
      const double sp = samples->average_spacing();
      pa.t0 = Length::absolute(prm.t0.resolve(sp));
      pa.t1 = Length::absolute(nl.t1());
      const CGAL::Non_local_point_set_surface_3<K> nlA(std::make_shared<const CGAL::PSS_sample_set_3>(A, np()), pa);
      Point_list PB = B;
      std::vector<double> r_fine(B.size()), r_result(B.size());
      CGAL::NLPSS::internal::parallel_for<CGAL::Parallel_tag>(B.size(), [&](std::size_t a) {
        const Point& q = B[a].first;
        const auto pr = nlA.project(CGAL::NLPSS::Vector3(q.x(), q.y(), q.z()));
        const CGAL::NLPSS::Vector3 d = CGAL::NLPSS::Vector3(q.x(), q.y(), q.z()) - pr.point;
        r_fine[a] = d.dot(nlA.fine_surface().evaluate(pr.point).normal);
        r_result[a] = d.dot(pr.normal);
        PB[a] = {Point(pr.point.x(), pr.point.y(), pr.point.z()), Vector(pr.normal.x(), pr.normal.y(), pr.normal.z())};
      });
      auto rms = [](const std::vector<double>& r) {
        double s2 = 0;
        for (double x : r) s2 += std::isfinite(x) ? x * x : 0.0;
        return std::sqrt(s2 / double((std::max<std::size_t>)(1, r.size())));
      };
      // The distance to the plane (PCA) of the 16 nearest results of the fitting set.
      Point_list RA(A.size());
      for (std::size_t k = 0; k < A.size(); ++k) {
        const CGAL::NLPSS::Vector3 x = nlA.project_sample(k).point;
        RA[k] = {Point(x.x(), x.y(), x.z()), Vector(0, 0, 1)};
      }
      const CGAL::PSS_sample_set_3 RS(RA, np());
      std::vector<double> r_plane(B.size());
      CGAL::NLPSS::internal::parallel_for<CGAL::Parallel_tag>(B.size(), [&](std::size_t a) {
        const CGAL::NLPSS::Vector3 q(B[a].first.x(), B[a].first.y(), B[a].first.z());
        thread_local std::vector<CGAL::NLPSS::Neighbor> nb;
        RS.k_nearest(q, 16, nb);
        CGAL::NLPSS::Vector3 c = CGAL::NLPSS::Vector3::Zero();
        for (const auto& x : nb) c += RS.point(x.first);
        c /= double(nb.size());
        Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
        for (const auto& x : nb) { const CGAL::NLPSS::Vector3 d = RS.point(x.first) - c; C += d * d.transpose(); }
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(C);
        r_plane[a] = (q - c).dot(eig.eigenvectors().col(0));
      });
      auto quantile = [](std::vector<double> r, double f) {
        for (double& x : r) x = std::abs(x);
        std::sort(r.begin(), r.end());
        return r[std::size_t(f * double(r.size() - 1))];
      };
      std::printf("# holdout,%s,t0=%.4g,score_fine=%.7g,score_result=%.7g,truth=%.7g,score_plane=%.7g,fine_q50=%.5g,"
                  "fine_q90=%.5g,fine_q99=%.5g\n",
                  name, nl.t0() / sp, rms(r_fine), rms(r_result), truth() ? evaluate(truth(), PB).rms : 0.0, rms(r_plane),
                  quantile(r_fine, 0.5), quantile(r_fine, 0.9), quantile(r_fine, 0.99));
    }
    nl_rows.push_back({name, "build=" + fmt("%.3g", build) + ";sum=" + fmt("%.3g", sum), Metrics(), total, meter.peak_kib()});
    return p;
  };
  std::vector<Point_list> nl_out;
  auto nlpss_parameters = [&]() {
    CGAL::NLPSS::Parameters prm;
    if (kv.count("paper")) prm = CGAL::NLPSS::Parameters::paper();
    if (kv.count("t0")) prm.t0 = Length::spacings(num("t0", 22));
    if (kv.count("t1")) prm.t1 = Length::spacings(num("t1", 3));
    if (kv.count("l")) prm.patch_size = Length::spacings(num("l", 5));
    prm.patch_resolution = int(num("n", 2));
    prm.h_factor = num("hf", 1);
    if (kv.count("h")) prm.h = num("h", 0);
    prm.alpha = num("alpha", prm.alpha);
    if (kv.count("tf")) prm.fallback_scale = Length::spacings(num("tf", 3));
    if (kv.count("est")) prm.estimator = kv["est"] == "disp" ? CGAL::NLPSS::Estimator::displacement : CGAL::NLPSS::Estimator::patch_centre;
    if (kv.count("orient")) prm.orientation = kv["orient"] == "grad" ? CGAL::NLPSS::Orientation::gradient : CGAL::NLPSS::Orientation::structure_tensor;
    if (kv.count("two")) { prm.two_stage = true; prm.second_stage_h_factor = num("two", 0.5); }
    if (kv.count("exact")) prm.exact_sum = num("exact", 1) != 0;
    if (kv.count("sum")) {
      const std::string v = kv["sum"];
      if (v == "exact") prm.sum = CGAL::NLPSS::Sum::exact;
      else if (v == "indexed") prm.sum = CGAL::NLPSS::Sum::indexed;
      else if (v == "clustered") prm.sum = CGAL::NLPSS::Sum::clustered;
      else throw CGAL::NLPSS::Invalid_parameter("sum must be exact, indexed or clustered");
    }
    if (kv.count("cell")) prm.coarse_cell = CGAL::NLPSS::Length::spacings(num("cell", 0));
    if (kv.count("K")) prm.max_candidates = int(num("K", 512));
    if (kv.count("tail")) prm.tail_samples = int(num("tail", 2048));
    if (kv.count("dim")) prm.index_dimension = int(num("dim", 8));
    if (kv.count("loo")) prm.leave_one_out = num("loo", 1) != 0;
    if (kv.count("excl")) prm.exclusion_radius = Length::spacings(num("excl", 0));
    if (kv.count("passes")) prm.passes = int(num("passes", 2));
    return prm;
  };
  const bool need_nlpss = methods.count("nlpss") || methods.count("twostep") || methods.count("nlbest");
  if (need_nlpss) nl_out.push_back(run_nlpss("nlpss", nlpss_parameters()));
  if (methods.count("paper")) {
    CGAL::NLPSS::Parameters prm = CGAL::NLPSS::Parameters::paper();
    prm.exact_sum = false;
    nl_out.push_back(run_nlpss("paper", prm));
  }
  rep.line("input", {"noisy", "", evaluate(truth(), pts), 0.0});
  for (std::size_t i = 0; i < nl_rows.size(); ++i) {
    nl_rows[i].m = evaluate(truth(), nl_out[i]);
    if (methods.count(nl_rows[i].method)) rep.line("best", nl_rows[i]);
  }

  // ---- the paper's Fig. 7 baseline: non-local point denoising (NLPSS filtering, the nlpss
  // run above), then APSS defined by the denoised points, onto which they are projected ----
  if (methods.count("twostep")) {
    const Point_list& denoised = nl_out.front();
    const auto denoised_set = std::make_shared<const CGAL::PSS_sample_set_3>(denoised, np());
    std::vector<Row> rows;
    for (double t : list("two_scales", "2,3,4,6")) {
      const auto t_start = Clock::now();
      Point_list p = denoised;
      // Scales in spacings of the noisy input, like every other method.
      CGAL::project_onto_point_set_surface<CGAL::Parallel_tag>(
          p, CGAL::APSS_surface_3<K>(denoised_set, Length::absolute(t * samples->average_spacing())), np());
      rows.push_back({"twostep", "t=" + fmt("%g", t), evaluate(truth(), p), nl_rows.front().seconds + seconds_since(t_start)});
    }
    rep.sweep(rows);
  }
  nl_out.clear();

  // ---- NLPSS at its best coarse scale: t0 sweep, the other parameters as for nlpss (the
  // nlpss run above is the sweep's point at its t0) ----
  if (methods.count("nlbest")) {
    std::vector<Row> rows;
    const double t0_default = nlpss_parameters().t0.value;
    for (double t0 : list("nl_t0", "9,12,15,22")) {
      Row r = nl_rows.front();
      if (t0 != t0_default) {
        auto prm = nlpss_parameters();
        prm.t0 = Length::spacings(t0);
        const Point_list p = run_nlpss("nlbest", prm);
        r = nl_rows.back();
        r.m = evaluate(truth(), p);
      }
      r.method = "nlbest";
      r.params = "t0=" + fmt("%g", t0);
      rows.push_back(r);
    }
    rep.sweep(rows);
  }

  // ---- local point set surfaces, scale sweep ----
  const std::vector<double> scales = list("scales", "2,4,6,8,12");
  auto local = [&](const std::string& name, auto make) {
    if (methods.count(name + "_auto")) {
      // The scale chosen by cross-validation (select_local_scale), timed with the projection.
      const Peak_meter meter(truth_kib);
      const auto t_start = Clock::now();
      const CGAL::NLPSS::Scale_selection sel = CGAL::NLPSS::select_local_scale<CGAL::Parallel_tag>(make(Length::spacings(1)));
      Point_list p = pts;
      CGAL::project_onto_point_set_surface<CGAL::Parallel_tag>(p, make(Length::absolute(sel.scale)), np());
      const double s = seconds_since(t_start);
      std::string scores;
      for (const auto& c : sel.scores)
        scores += " " + fmt("%.3g", c.scale / samples->average_spacing()) + ":" + fmt("%.4g", c.cv_rms) +
                  (c.self_influence > 0 ? "/h=" + fmt("%.3g", c.self_influence) + "/e=" + fmt("%.3g", c.error_rms) : "");
      std::printf("# %s_auto: t %.3g s (scores%s)\n", name.c_str(), sel.scale / samples->average_spacing(), scores.c_str());
      rep.line("auto", {name + "_auto", "t=" + fmt("%.3g", sel.scale / samples->average_spacing()), evaluate(truth(), p), s,
                        meter.peak_kib()});
    }
    if (!methods.count(name)) return;
    std::vector<Row> rows;
    for (double t : scales) {
      const Peak_meter meter(truth_kib);
      const auto t_start = Clock::now();
      Point_list p = pts;
      CGAL::project_onto_point_set_surface<CGAL::Parallel_tag>(p, make(Length::spacings(t)), np());
      const double s = seconds_since(t_start);
      const long peak = meter.peak_kib();
      rows.push_back({name, "t=" + fmt("%g", t), evaluate(truth(), p), s, peak});
    }
    rep.sweep(rows);
  };
  local("spss", [&](Length t) { return CGAL::SPSS_surface_3<K>(samples, t); });
  local("imls", [&](Length t) { return CGAL::IMLS_surface_3<K>(samples, t); });
  local("apss", [&](Length t) { return CGAL::APSS_surface_3<K>(samples, t); });
  local("rimls", [&](Length t) { return CGAL::RIMLS_surface_3<K>(samples, t); });
  local("hpss", [&](Length t) { return CGAL::HPSS_surface_3<K>(samples, t); });

  // ---- CGAL smoothers: k sweep, metrics after each iteration ----
  if (methods.count("jet")) {
    std::vector<Row> rows;
    const int iters = int(num("jet_iter", 2));
    for (double k : list("jet_k", "12,24,48")) {
      Point_list p = pts;
      double s = 0;
      for (int it = 1; it <= iters; ++it) {
        const auto t_start = Clock::now();
        CGAL::jet_smooth_point_set<CGAL::Parallel_tag>(p, unsigned(k), CGAL::parameters::point_map(point_map()));
        s += seconds_since(t_start);
        Point_list q = p;  // normals of the smoothed points, not timed
        CGAL::jet_estimate_normals<CGAL::Parallel_tag>(q, 18, np());
        rows.push_back({"jet", "k=" + fmt("%g", k) + ";iter=" + std::to_string(it), evaluate(truth(), q), s});
      }
    }
    rep.sweep(rows);
  }
  if (methods.count("bilateral")) {
    std::vector<Row> rows;
    const int iters = int(num("bil_iter", 3));
    const double sharpness = num("sharpness", 25);
    for (double k : list("bil_k", "12,24,48")) {
      Point_list p = pts;
      double s = 0;
      for (int it = 1; it <= iters; ++it) {
        const auto t_start = Clock::now();
        CGAL::bilateral_smooth_point_set<CGAL::Parallel_tag>(p, unsigned(k), np().sharpness_angle(sharpness));
        s += seconds_since(t_start);
        rows.push_back({"bilateral", "k=" + fmt("%g", k) + ";iter=" + std::to_string(it), evaluate(truth(), p), s});
      }
    }
    rep.sweep(rows);
  }

  // ---- PCL MovingLeastSquares: search radius sweep ----
  if (methods.count("pcl")) {
    if (!nlpss_bench::pcl_available()) {
      std::printf("# pcl: nlpss_accuracy was built without PCL (Debian libpcl-dev), method skipped\n");
    } else {
      std::vector<std::array<double, 3>> xyz(N);
      for (std::size_t i = 0; i < N; ++i) xyz[i] = {pts[i].first.x(), pts[i].first.y(), pts[i].first.z()};
      const int order = int(num("pcl_order", 2));
      std::vector<Row> rows;
      for (double r : list("pcl_r", "4,6,9,14")) {
        const auto t_start = Clock::now();
        const auto out = nlpss_bench::pcl_mls_smooth(xyz, r * samples->average_spacing(), order,
                                                     int(num("threads", 0)));
        const double s = seconds_since(t_start);
        Point_list p;
        p.reserve(out.size());
        for (const auto& q : out) p.push_back({Point(q[0], q[1], q[2]), Vector(q[3], q[4], q[5])});
        if (p.size() != N) std::printf("# pcl r=%g: %zu of %zu points returned\n", r, p.size(), N);
        rows.push_back({"pcl", "r=" + fmt("%g", r) + ";order=" + std::to_string(order), evaluate(truth(), p), s});
      }
      rep.sweep(rows);
    }
  }
  return 0;
}

// Malformed numbers (std::stod) and invalid parameters (Invalid_parameter) end with a message
// and exit code 2, not an uncaught exception.
int main(int argc, char** argv)
{
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "nlpss_accuracy: %s\n", e.what());
    return 2;
  }
}
