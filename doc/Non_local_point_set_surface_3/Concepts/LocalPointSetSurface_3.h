// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
/*!
\ingroup PkgNLPSSConcepts
\cgalConcept

A local point set surface at one scale t over a shared `CGAL::PSS_sample_set_3`: an
implicit function f (signed distance to the local primitive fitted at x, negative inside)
and an MLS projection. `CGAL::Non_local_point_set_surface_3` is composed over any model.

\cgalHasModel `CGAL::SPSS_surface_3`
\cgalHasModel `CGAL::IMLS_surface_3`
\cgalHasModel `CGAL::APSS_surface_3`
\cgalHasModel `CGAL::RIMLS_surface_3`
\cgalHasModel `CGAL::HPSS_surface_3`

All models derive from `CGAL::NLPSS::internal::Local_PSS_base`, which implements the support
rule, the projection loop and the kernel-typed interface; a new model only provides its fit.
*/
class LocalPointSetSurface_3
{
public:
  /// the kernel (only `FT`, `Point_3` and `Vector_3` are used).
  typedef unspecified_type Geom_traits;
  /// the number type of the kernel.
  typedef Geom_traits::FT FT;
  /// the point type of the kernel.
  typedef Geom_traits::Point_3 Point_3;
  /// the type of the leave-one-out guard: while alive, the given sample is ignored by this
  /// thread's fits over the given sample set. Constructed from the sample set and a sample
  /// index (`std::size_t(-1)`: none).
  typedef unspecified_type Leave_out;

  /// the surface at scale `t` (absolute, or in average spacings) over shared samples.
  LocalPointSetSurface_3(std::shared_ptr<const CGAL::PSS_sample_set_3> samples, CGAL::NLPSS::Length t);

  /// the samples the surface is defined over.
  const CGAL::PSS_sample_set_3& samples() const;
  /// the shared pointer to the samples.
  std::shared_ptr<const CGAL::PSS_sample_set_3> sample_set() const;
  /// the scale t, absolute.
  double scale() const;
  /// the same model at scale `t`, sharing the samples (the NLPSS fallback uses it).
  LocalPointSetSurface_3 at_scale(CGAL::NLPSS::Length t) const;
  /// f(x) and the unit primitive normal at x.
  CGAL::NLPSS::PSS_evaluation evaluate(const CGAL::NLPSS::Vector3& x) const;
  /// the MLS projection of x, with its normal, iteration count and flags; its iterations
  /// start at `*start` if given (a point near the surface close to x), else at x.
  CGAL::NLPSS::PSS_projection project(const CGAL::NLPSS::Vector3& x, const CGAL::NLPSS::Vector3* start = nullptr) const;
  /// the local primitive fitted at q (used for patches relative to the coarse surface and
  /// by the cross-validation of `CGAL::NLPSS::Scale_selection`).
  CGAL::NLPSS::internal::Algebraic_sphere primitive(const CGAL::NLPSS::Vector3& q, unsigned& flags) const;
  /// the implicit function, as CGAL's `ImplicitFunction` expects it.
  FT operator()(const Point_3& p) const;
  /// the MLS projection of p, on kernel points.
  Point_3 project(const Point_3& p) const;
};
