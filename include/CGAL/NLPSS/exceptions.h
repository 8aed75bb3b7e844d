// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_NLPSS_EXCEPTIONS_H
#define CGAL_NLPSS_EXCEPTIONS_H

#include <stdexcept>
#include <string>

namespace CGAL {
namespace NLPSS {

/// \ingroup PkgNLPSSRef
/// Thrown when the input point set defines no surface: empty or too small,
/// NaN or infinite coordinates, zero normals, all samples at one point or on one line.
/// These checks hold in Release builds (they are not `CGAL_precondition`s).
class Invalid_point_set : public std::invalid_argument
{
public:
  /// `what` says why; the message is `"NLPSS: invalid point set: " + what`.
  explicit Invalid_point_set(const std::string& what)
    : std::invalid_argument("NLPSS: invalid point set: " + what) {}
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
