// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Projections per second of the five local models (single thread) at N samples and scale
// t (in average spacings), and of NLPSS (exact non-local sum). Not run in CI (a smoke run is,
// with --benchmark_filter=Smoke). Reference: MeshLab's APSS projects about 57k points per
// second single-threaded at ~16 neighbours; the paper's Table I gives NLPSS 6383 / 689 / 143
// projections per second at 25k / 173k / 413k samples.
#include <CGAL/APSS_surface_3.h>
#include <CGAL/HPSS_surface_3.h>
#include <CGAL/IMLS_surface_3.h>
#include <CGAL/Non_local_point_set_surface_3.h>
#include <CGAL/RIMLS_surface_3.h>
#include <CGAL/SPSS_surface_3.h>
#include <benchmark/benchmark.h>
#include <nlpss_test_shapes.h>

#include <map>

using namespace nlpss_test;
using CGAL::NLPSS::Length;

static std::shared_ptr<const CGAL::PSS_sample_set_3> samples_of_size(std::size_t n)
{
  static std::map<std::size_t, std::shared_ptr<const CGAL::PSS_sample_set_3>> cache;
  auto& s = cache[n];
  if (!s) {
    const Mesh m = make_shape("bumpy_sphere");
    s = std::make_shared<const CGAL::PSS_sample_set_3>(sample(m, n, 0.003 * bbox_diagonal(m), 1, Normals::exact), np());
  }
  return s;
}

template <class Model>
static void BM_project(benchmark::State& state)
{
  const auto s = samples_of_size(std::size_t(state.range(0)));
  const Model model(s, Length::spacings(double(state.range(1))));
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(model.project(s->point(i)));
    i = (i + 7919) % s->size();
  }
  state.counters["proj/s"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}

static void local_args(benchmark::internal::Benchmark* b)
{
  for (long n : {25000L, 173000L, 413000L})
    for (long t : {2L, 4L, 15L}) b->Args({n, t});
  b->Unit(benchmark::kMicrosecond);
}
BENCHMARK_TEMPLATE(BM_project, CGAL::SPSS_surface_3<K>)->Apply(local_args);
BENCHMARK_TEMPLATE(BM_project, CGAL::IMLS_surface_3<K>)->Apply(local_args);
BENCHMARK_TEMPLATE(BM_project, CGAL::APSS_surface_3<K>)->Apply(local_args);
BENCHMARK_TEMPLATE(BM_project, CGAL::RIMLS_surface_3<K>)->Apply(local_args);
BENCHMARK_TEMPLATE(BM_project, CGAL::HPSS_surface_3<K>)->Apply(local_args);

// NLPSS filtering cost per sample (the non-local sum with precomputed descriptors), 1 thread.
static void BM_nlpss_project_sample(benchmark::State& state)
{
  const auto s = samples_of_size(std::size_t(state.range(0)));
  const CGAL::Non_local_point_set_surface_3<K> nl(s, CGAL::NLPSS::Parameters());
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(nl.project_sample(i));
    i = (i + 7919) % s->size();
  }
  state.counters["proj/s"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_nlpss_project_sample)->Arg(25000)->Arg(173000)->Unit(benchmark::kMillisecond);

// Keeps the benchmark compiling and running in CI within a second.
static void BM_Smoke(benchmark::State& state)
{
  const auto s = samples_of_size(2000);
  const CGAL::APSS_surface_3<K> apss(s, Length::spacings(4));
  std::size_t i = 0;
  for (auto _ : state) { benchmark::DoNotOptimize(apss.project(s->point(i))); i = (i + 1) % s->size(); }
}
BENCHMARK(BM_Smoke)->Iterations(200);

BENCHMARK_MAIN();
