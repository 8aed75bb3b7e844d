// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Accuracy study: RMS distance to the true surface of noisy samples filtered by local APSS
// (scale sweep) and by NLPSS (paper formulation and defaults, or any parameters given).
//   nlpss_accuracy SHAPE N SIGMA_PERCENT [key=value ...]
// keys: t0 t1 l n hf h alpha est=disp|centre orient=grad|st apss=0|1 seed paper=1 exact=0|1 K tail dim
//       two=H2FACTOR loo=0|1 excl=L diag=1 exact_normals=1
#include <CGAL/APSS_surface_3.h>
#include <CGAL/Non_local_point_set_surface_3.h>
#include <CGAL/point_set_surface_projection.h>
#include <nlpss_test_shapes.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

using namespace nlpss_test;
using CGAL::NLPSS::Length;

int main(int argc, char** argv)
{
  if (argc < 4) { std::fprintf(stderr, "usage: %s SHAPE N SIGMA_PERCENT [key=value ...]\n", argv[0]); return 2; }
  const std::string shape = argv[1];
  const std::size_t N = std::stoul(argv[2]);
  const double sigma_pc = std::stod(argv[3]);
  std::map<std::string, std::string> kv;
  for (int i = 4; i < argc; ++i) {
    std::string a = argv[i];
    const auto e = a.find('=');
    if (e != std::string::npos) kv[a.substr(0, e)] = a.substr(e + 1);
  }
  auto num = [&](const char* k, double d) { return kv.count(k) ? std::stod(kv[k]) : d; };
  const Mesh mesh = make_shape(shape);
  const Ground_truth gt(mesh);
  const Point_list pts = sample(mesh, N, sigma_pc / 100 * bbox_diagonal(mesh), std::uint64_t(num("seed", 1)),
                                kv.count("exact_normals") ? Normals::exact : Normals::estimated);
  const auto samples = std::make_shared<const CGAL::PSS_sample_set_3>(pts, np());
  std::printf("%s N=%zu sigma=%g%%: noisy RMS %.5g (spacing %.4g)\n", shape.c_str(), N, sigma_pc, gt.errors(pts).rms,
              samples->average_spacing());
  double best = 1e300, best_t = 0;
  if (num("apss", 1) != 0) {
    for (double t : {2, 3, 4, 6, 8, 10, 15}) {
      Point_list p = pts;
      CGAL::project_onto_point_set_surface<CGAL::Parallel_tag>(p, CGAL::APSS_surface_3<K>(samples, Length::spacings(t)), np());
      const double e = gt.errors(p).rms;
      std::printf("  APSS t=%-4g RMS %.5g\n", t, e);
      if (e < best) { best = e; best_t = t; }
    }
    std::printf("  best APSS: t=%g RMS %.5g\n", best_t, best);
  }
  CGAL::NLPSS::Parameters prm;
  if (kv.count("paper")) prm = CGAL::NLPSS::Parameters::paper();
  prm.t0 = Length::spacings(num("t0", 15));
  prm.t1 = Length::spacings(num("t1", 3));
  if (kv.count("l")) prm.patch_size = Length::spacings(num("l", 5));
  prm.patch_resolution = int(num("n", 2));
  prm.h_factor = num("hf", 1);
  if (kv.count("h")) prm.h = num("h", 0);
  prm.alpha = num("alpha", prm.alpha);
  if (kv.count("est")) prm.estimator = kv["est"] == "disp" ? CGAL::NLPSS::Estimator::displacement : CGAL::NLPSS::Estimator::patch_centre;
  if (kv.count("orient")) prm.orientation = kv["orient"] == "grad" ? CGAL::NLPSS::Orientation::gradient : CGAL::NLPSS::Orientation::structure_tensor;
  if (kv.count("two")) { prm.two_stage = true; prm.second_stage_h_factor = num("two", 0.5); }
  if (kv.count("exact")) prm.exact_sum = num("exact", 1) != 0;
  if (kv.count("K")) prm.max_candidates = int(num("K", 512));
  if (kv.count("tail")) prm.tail_samples = int(num("tail", 2048));
  if (kv.count("dim")) prm.index_dimension = int(num("dim", 8));
  if (kv.count("loo")) prm.leave_one_out = num("loo", 1) != 0;
  if (kv.count("excl")) prm.exclusion_radius = Length::spacings(num("excl", 0));
  const auto t_start = std::chrono::steady_clock::now();
  CGAL::Non_local_point_set_surface_3<K> nl(samples, prm);
  const auto t_built = std::chrono::steady_clock::now();
  Point_list p = pts;
  std::vector<CGAL::NLPSS::Vector3> out(N);
  CGAL::NLPSS::internal::parallel_for<CGAL::Parallel_tag>(N, [&](std::size_t i) { out[i] = nl.project_sample(i).point; });
  for (std::size_t i = 0; i < N; ++i) p[i].first = Point(out[i].x(), out[i].y(), out[i].z());
  const auto t_done = std::chrono::steady_clock::now();
  const auto e = gt.errors(p);
  Point_list b = pts;
  for (std::size_t i = 0; i < N; ++i) b[i].first = Point(nl.base_point(i).x(), nl.base_point(i).y(), nl.base_point(i).z());
  std::printf("  NLPSS h=%.4g (sample noise %.4g, patch noise %.4g): RMS %.5g p95 %.5g | S_t0 RMS %.5g | ratio to best APSS %.3f | build %.2fs sum %.2fs\n",
              nl.h(), nl.estimated_sample_noise(), nl.estimated_patch_noise(), e.rms, e.p95, gt.errors(b).rms,
              best < 1e300 ? e.rms / best : 0.0, std::chrono::duration<double>(t_built - t_start).count(),
              std::chrono::duration<double>(t_done - t_built).count());
  if (kv.count("diag")) {
    // Weight diagnostics: effective number of samples (sum w)^2 / sum w^2 and the share of
    // weight beyond t0 (truly non-local), averaged over 100 samples.
    double keff = 0, far = 0;
    const std::size_t step = N / 100;
    for (std::size_t i = 0; i < N; i += step) {
      const auto w = nl.weights_of_sample(i);
      double s1 = 0, s2 = 0, sf = 0;
      for (std::size_t j = 0; j < N; ++j) {
        s1 += w[j]; s2 += w[j] * w[j];
        if ((samples->point(j) - samples->point(i)).norm() > nl.t0()) sf += w[j];
      }
      keff += s1 * s1 / s2 / 100; far += sf / s1 / 100;
    }
    std::printf("  weights: effective count %.1f, share beyond t0 %.3f\n", keff, far);
  }
  return 0;
}
