// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_NLPSS_EXCEPTIONS_H
#define CGAL_NLPSS_EXCEPTIONS_H

#include <cstdio>
#include <stdexcept>
#include <string>

namespace CGAL {
namespace NLPSS {

/// \ingroup PkgNLPSSRef
/// Thrown when the input point set defines no surface: empty or too small,
/// NaN or infinite coordinates, zero normals, all samples at one point or on one line, or
/// normals not consistently oriented (`Inconsistent_normal_orientation`).
/// These checks hold in Release builds (they are not `CGAL_precondition`s).
class Invalid_point_set : public std::invalid_argument
{
public:
  /// `what` says why; the message is `"NLPSS: invalid point set: " + what`.
  explicit Invalid_point_set(const std::string& what)
    : std::invalid_argument("NLPSS: invalid point set: " + what) {}
};

/*!
\ingroup PkgNLPSSRef
Thrown by `PSS_sample_set_3` built from a point range (hence by every function of this package
that takes one) when the normals given are not consistently oriented: the fraction of close
neighbour pairs with opposite normals (see `PSS_sample_set_3::normal_orientation_disagreement()`)
exceeds `PSS_sample_set_3::maximum_normal_orientation_disagreement`. Scanner normals without
orientation or partly flipped give this; the surface would otherwise be wrong without a word.
An `Invalid_point_set`; the message gives the measured fraction and what to do.
*/
class Inconsistent_normal_orientation : public Invalid_point_set
{
public:
  /// `fraction` is the measured fraction, `threshold` the largest accepted one.
  Inconsistent_normal_orientation(double fraction, double threshold)
    : Invalid_point_set(finding(fraction, threshold) + "; orient them first, e.g. with CGAL::mst_orient_normals, "
                                                       "or pass CGAL::NLPSS::parameters::reorient_normals(true)"),
      m_fraction(fraction), m_threshold(threshold) {}
  /// The measured fraction of close neighbour pairs with opposite normals, in [0, 1].
  double fraction() const { return m_fraction; }
  /// The largest fraction accepted, `PSS_sample_set_3::maximum_normal_orientation_disagreement`.
  double threshold() const { return m_threshold; }
  /// What was measured, in words (the message without its prefix and without the advice).
  std::string finding() const { return finding(m_fraction, m_threshold); }

private:
  static std::string finding(double fraction, double threshold)
  {
    auto percent = [](double x) {
      char b[32];
      std::snprintf(b, sizeof b, "%.1f%%", 100 * x);
      return std::string(b);
    };
    return "the normals are not consistently oriented: " + percent(fraction) +
           " of the pairs of close neighbours have opposite normals (at most " + percent(threshold) +
           " accepted: consistently oriented normals give up to about 20%, random signs 50%)";
  }
  double m_fraction, m_threshold;
};

/// \ingroup PkgNLPSSRef
/// Thrown by constructors and `select_local_scale()` when the `callback` asked to stop.
class Operation_cancelled : public std::runtime_error
{
public:
  Operation_cancelled() : std::runtime_error("NLPSS: cancelled by the callback") {}
};

/// \ingroup PkgNLPSSRef
/// Thrown when a parameter is out of its domain (non-positive scale, `t1 >= t0`, `n < 1`, ...).
class Invalid_parameter : public std::invalid_argument
{
public:
  /// `what` says which parameter and why; the message is `"NLPSS: invalid parameter: " + what`.
  explicit Invalid_parameter(const std::string& what)
    : std::invalid_argument("NLPSS: invalid parameter: " + what) {}
};

} // namespace NLPSS
} // namespace CGAL

#endif // CGAL_NLPSS_EXCEPTIONS_H
