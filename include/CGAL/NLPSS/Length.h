// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_NLPSS_LENGTH_H
#define CGAL_NLPSS_LENGTH_H

#include <CGAL/NLPSS/exceptions.h>
#include <cmath>
#include <string>

namespace CGAL {
namespace NLPSS {

/*!
\ingroup PkgNLPSSRef
A length given either in absolute units or as a multiple of the average spacing `s` of the
samples (see `CGAL::PSS_sample_set_3`). `Length::spacings(15)` is "t = 15 s".
*/
struct Length
{
  /// The length, in average spacings or in absolute units (see `in_spacing_units`).
  double value = 0;
  /// Whether `value` is a multiple of the average spacing (true) or absolute (false).
  bool in_spacing_units = true;

  /// `v` average spacings.
  static Length spacings(double v) { return Length{v, true}; }
  /// The absolute length `v`.
  static Length absolute(double v) { return Length{v, false}; }

  /// The absolute length for the average spacing `s`.
  double resolve(double s) const { return in_spacing_units ? value * s : value; }

  /// Throws `Invalid_parameter` unless the value is finite and positive.
  void check_positive(const char* name) const
  {
    if (!(value > 0) || !std::isfinite(value))
      throw Invalid_parameter(std::string(name) + " must be finite and positive (got " +
                              std::to_string(value) + ")");
  }
};

} // namespace NLPSS
} // namespace CGAL

#endif
