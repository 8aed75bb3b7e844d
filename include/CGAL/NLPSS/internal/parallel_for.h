// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_NLPSS_INTERNAL_PARALLEL_FOR_H
#define CGAL_NLPSS_INTERNAL_PARALLEL_FOR_H

// The one place where this package runs loops in parallel, reports progress and honours
// cancellation. Iterations are independent and each writes only its own output, so results
// are bit-identical for any number of threads.

#include <CGAL/tags.h>
#include <algorithm>
#include <cstdint>
#include <functional>
#include <type_traits>
#include <vector>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#endif

namespace CGAL {
namespace NLPSS {
namespace internal {

/// Progress callback as in CGAL's Point_set_processing_3: called with a fraction in [0, 1]
/// from the calling thread; returning false cancels.
using Callback = std::function<bool(double)>;

// Maps the progress of a sub-task onto [begin, end] of the caller's callback.
inline Callback sub_callback(const Callback& cb, double begin, double end)
{
  if (!cb) return Callback();
  return [cb, begin, end](double f) { return cb(begin + (end - begin) * f); };
}

// The callbacks of consecutive stages of predicted costs: stage k maps its own progress onto
// its share of the total cost, so that the fraction grows in proportion to the time and a
// bar's linear ETA (elapsed (1 - f) / f) is right while the predictions are.
class Stage_callbacks
{
public:
  Stage_callbacks(const Callback& cb, const std::vector<double>& costs) : m_cb(cb), m_end(costs.size())
  {
    double total = 0;
    for (double c : costs) total += (std::max)(c, 0.0);
    double sum = 0;
    for (std::size_t k = 0; k < costs.size(); ++k) {
      sum += (std::max)(costs[k], 0.0);
      m_end[k] = total > 0 ? sum / total : double(k + 1) / double(costs.size());
    }
  }
  double begin(std::size_t k) const { return k == 0 ? 0.0 : m_end[k - 1]; }
  double end(std::size_t k) const { return m_end[k]; }
  Callback operator[](std::size_t k) const { return sub_callback(m_cb, begin(k), end(k)); }
  // Stage k is done; false if the callback cancelled.
  bool done(std::size_t k) const { return !m_cb || m_cb(end(k)); }

private:
  Callback m_cb;
  std::vector<double> m_end;
};

// Runs body(i) for i in [0, n), in the order `order` if given (a permutation of [0, n): an
// order in which consecutive iterations touch the same memory). Returns false if the callback
// cancelled; the iterations already done are then done, the rest not.
template <class ConcurrencyTag, class Body>
bool parallel_for(std::size_t n, const Body& body, const Callback& callback = Callback(),
                  const std::vector<std::uint32_t>* order = nullptr)
{
  constexpr bool parallel =
#ifdef CGAL_LINKED_WITH_TBB
      std::is_convertible<ConcurrencyTag, Parallel_tag>::value;
#else
      false;  // without TBB, Parallel_tag runs sequentially
#endif
  // Batches keep callback calls in the calling thread and about 200 per loop.
  const std::size_t batch = callback ? (std::max<std::size_t>)(64, n / 200 + 1) : n;
  for (std::size_t begin = 0; begin < n; begin += batch) {
    const std::size_t end = (std::min)(n, begin + batch);
    if constexpr (parallel) {
#ifdef CGAL_LINKED_WITH_TBB
      tbb::parallel_for(tbb::blocked_range<std::size_t>(begin, end, 16),
                        [&](const tbb::blocked_range<std::size_t>& r) {
                          for (std::size_t i = r.begin(); i != r.end(); ++i) body(order ? std::size_t((*order)[i]) : i);
                        });
#endif
    } else {
      for (std::size_t i = begin; i < end; ++i) body(order ? std::size_t((*order)[i]) : i);
    }
    if (callback && !callback(double(end) / double(n))) return false;
  }
  return true;
}

} // namespace internal
} // namespace NLPSS
} // namespace CGAL

#endif
