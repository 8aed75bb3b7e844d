// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_NLPSS_PARAMETERS_H
#define CGAL_NLPSS_PARAMETERS_H

#include <CGAL/NLPSS/Length.h>
#include <CGAL/NLPSS/exceptions.h>

#include <algorithm>
#include <optional>
#include <string>

namespace CGAL {
namespace NLPSS {

/// \ingroup PkgNLPSSRef
/// How the patch is rotated about the normal to make descriptors rotation invariant.
enum class Orientation {
  /// The paper's eq. (7): the axis points along the Gaussian-weighted patch gradient.
  /// Undefined where the gradient vanishes (plateaus, tops of bumps, ridge crests).
  gradient,
  /// The dominant axis of the Gaussian-weighted structure tensor of the patch, well defined
  /// at ridges and crests; its sign (defined by the gradient, hence unreliable where the
  /// gradient is weak) is made irrelevant by comparing patches also rotated by 180 degrees
  /// (the minimum of both distances; an exact permutation of the grid). Default.
  structure_tensor
};

/// \ingroup PkgNLPSSRef
/// Which per-sample value the non-local mean averages.
enum class Estimator {
  /// The paper's eq. (5): the raw displacement m(p_i) = f^t0(p_i) of eq. (4).
  displacement,
  /// The fine-scale displacement at the patch centre, -M_i(0, 0) = -f^t1(Pi^t0(p_i)): the
  /// value that the patch descriptor actually describes. Measured worse than `displacement` on
  /// every test shape (see the user manual), kept for the study.
  patch_centre
};

/// \ingroup PkgNLPSSRef
/// How f_NL is evaluated at a point x that is not a sample (meshing, `project(x)`). At the
/// samples both give the construction's results.
enum class Evaluation {
  /// Eq. 11 as written: f_NL(x) = f^t0(x) - m_NL(x*), x* = Pi^t0(x), m_NL(x*) from the patch
  /// at x* and its own non-local mean: the cost of one projection of a sample per evaluation.
  exact,
  /// f^t0 and m_NL blended from the construction's results at the 8 samples nearest to x:
  /// `f_NL(x) = sum_j w_j (s_j(x) - h_j) / sum_j w_j`, `s_j` the coarse primitive fitted at
  /// Pi^t0(p_j) (a signed distance, cached by the construction), `h_j` the height of the
  /// result at p_j above it, `w_j = (1 - d_j^2 / d_8^2)^2` (continuous in x). Each term is the
  /// distance to the coarse primitive offset through the result at p_j, so the zero set passes
  /// near the filtered samples. One 8-nearest-neighbour search per evaluation (2-3 us at 50k
  /// samples, against about 60 us for a coarse projection): meshing 50 000 samples costs
  /// about Poisson's time (user manual, section "Fast Evaluation for Meshing").
  interpolated
};

/// \ingroup PkgNLPSSRef
/// How the non-local sums of eq.\ (5) run over the samples.
enum class Sum {
  /// Every sample: O(N) per evaluation, the reference.
  exact,
  /// The `max_candidates` nearest patches in a kd-tree over a PCA projection of the
  /// descriptors, ranked by their exact distance, plus an unbiased systematic subsample of
  /// `tail_samples` of the others.
  indexed,
  /// A tree of descriptor clusters guided by a Gaussian model of each: the clusters that
  /// carry most of the weight exactly, those over which the weight is nearly constant whole
  /// (from per-cluster sums), a weight-proportional systematic sample of the others
  /// (unbiased); a bounded cost per evaluation, whatever the number of samples. Default.
  /// The RMS to the truth against `exact` is measured in the user manual (section "Sums").
  clustered
};

/*!
\ingroup PkgNLPSSRef
\brief The parameters of the non-local point set surface (the arguments that CGAL's closed
named-parameter list cannot carry). Lengths default to multiples of the average spacing `s`.
*/
struct Parameters
{
  /// Coarse scale t0 of the base surface S_t0 (paper: 10 to 20 s). Default 22 s: with the
  /// automatic t1, the best of 9 / 15 / 22 / 32 s on the benchmark's shapes at 50k samples is
  /// 22 or 32 s on the procedural shapes and 15-22 s on the scanned models (22 s within 2.3 %
  /// of the best there; user manual, "The Fine Scale").
  Length t0 = Length::spacings(22);
  /// Fine scale t1 of the patch values (paper: 2 to 4 s). Must be smaller than t0. Unset (the
  /// default): chosen from the noise, `automatic_t1_per_noise` times the noise estimated by the
  /// fallback's cross-validation (its prediction error), at least `automatic_t1_minimum`
  /// spacings and at most t0 / 2. The patches must see the relief above the noise of their
  /// values: at a fixed t1 in spacings, the noise of a patch value grows with the noise of the
  /// samples, and the non-local mean then averages displacements by patches that are similar
  /// only by their noise (user manual, "The Fine Scale").
  std::optional<Length> t1;
  /// The automatic t1 in units of the estimated noise.
  static constexpr double automatic_t1_per_noise = 5;
  /// The smallest automatic t1, in average spacings (the paper's 2 to 4 s: clean input).
  static constexpr double automatic_t1_minimum = 3;
  /// The fine scale for a given noise estimate (absolute) and the scales it depends on.
  static double automatic_t1(double noise, double spacing, double t0)
  {
    return (std::min)(t0 / 2, (std::max)(automatic_t1_minimum * spacing, automatic_t1_per_noise * noise));
  }
  /// The coarse surface S_t0 is fitted to cell representatives of the samples (the mean
  /// position and normal of the samples in cubes of this side, weighted by their number; see
  /// `PSS_sample_set_3::cell_representatives()`; a sample left out of its fit is left out of
  /// its cell): S_t0 is smooth at scale t0, and its fits have about (t0 / cell)^2 neighbours
  /// instead of thousands. Unset (the default): t0 / 7.5, `default_coarse_cells_per_t0`
  /// (measured at 50k samples, sigma 0.5 %, on eight shapes: RMS to the truth within 0.4 % of
  /// S_t0 over the samples; at 413k on the dimpled sphere +0.9 % and the coarse stage 2.2x as
  /// fast; cells of t0 / 4 cost +1.6 % on the blob at 50k and +4 % at 413k), or twice the
  /// noise where that is larger (the fallback's cross-validated prediction error: smaller
  /// cubes cut the noise band into layers, and the fits ran over more representatives without
  /// averaging more; see `Non_local_point_set_surface_3::coarse_cell_side()`). S_t1, where
  /// it is fitted over cells (cubes of twice this side in proportion to t1 / t0), gets cubes of
  /// at least 1.5 times the noise likewise. Given, both keep their proportion. 0: S_t0 over the
  /// samples themselves. The cubes are axis-aligned: a rotated copy of the samples gets a
  /// result equal to the rotated result only statistically (with 0, to rounding).
  std::optional<Length> coarse_cell;
  /// t0 divided by the default `coarse_cell`.
  static constexpr double default_coarse_cells_per_t0 = 7.5;
  /// Side l of the square patch on the tangent plane; default t0 / 3 (paper section III.C).
  std::optional<Length> patch_size;
  /// Patch resolution n: patches of (2n + 1)^2 values (paper: 5 x 5, n = 2).
  int patch_resolution = 2;
  /// Similarity h of eq.\ (9), absolute. Default: `h_factor` times the estimated noise of the
  /// patch distances (see `Non_local_point_set_surface_3::estimated_patch_noise()`).
  std::optional<double> h;
  /// Multiplier of the automatic h.
  double h_factor = 1.0;
  /// Weight alpha of the fallback (paper section III.C, last paragraph): where the sum W of
  /// the similarity weights is small against alpha times the mass M of the fallback's kernel,
  /// the result is the local model at the fallback scale (its samples count as alpha
  /// perfectly similar patches each): lambda = W / (W + alpha M). 0 disables the fallback
  /// (the non-local mean alone, S_t0 where nothing is similar).
  double alpha = 1.0;
  /// Scale t_f of the fallback local model. Default: the local model's automatic scale
  /// (`select_local_scale()`, candidates up to 32 s), about t1 or less on clean input and
  /// larger on noisy input. Given, it is only scored (the noise estimate).
  std::optional<Length> fallback_scale;
  /// The rotation of the patches about the normal (eq.\ 7).
  Orientation orientation = Orientation::structure_tensor;
  /// The value the non-local mean averages (eq.\ 5).
  Estimator estimator = Estimator::displacement;
  /// Patch values relative to the coarse surface: M(i, j) = f^t1(x_ij) - f^t0(x_ij), with
  /// f^t0 the coarse primitive fitted at Pi^t0(x). The paper's eq. (6) samples f^t1 alone
  /// on the tangent plane, which adds the curvature of S_t0 to every patch (at l = t0/3 it
  /// is of the order of the noise) and makes patches of one relief on differently curved
  /// parts dissimilar; the paper's text describes M as "the increment with respect to the
  /// coarse surface", which is what this computes. Default true.
  bool relative_to_coarse = true;
  /// Samples closer than this to Pi^t0(x) get no non-local weight (only the spatial alpha
  /// term). Their patches share samples of S_t1 with the patch of x, hence its noise, so they
  /// look similar because of the noise and reproduce it (measured on a smooth blob). Default:
  /// t1 + l / sqrt(2), the distance beyond which two patches share no sample; 0 disables it.
  std::optional<Length> exclusion_radius;
  /// Sample i's own patch is computed from S_t1 without p_i (leave-one-out), so that the
  /// noise of m(p_i) and the noise of its descriptor are independent. Default true.
  bool leave_one_out = true;
  /// Two-stage estimator (as BM3D's): the weights compare stage-one denoised patches (the
  /// weighted mean of the patches similar to each patch) with similarity
  /// `second_stage_h_factor * h`. Doubles the cost. Default true: the only variant of the
  /// study that beats the best local APSS on self-similar shapes (see the user manual).
  bool two_stage = true;
  /// The similarity of the second stage, as a multiple of h.
  double second_stage_h_factor = 0.3;
  /// The policy of the non-local sums (see `Sum`; default `Sum::clustered`).
  Sum sum = Sum::clustered;
  /// `true` is `sum = Sum::exact` (kept for compatibility).
  bool exact_sum = false;
  /// The policy in effect: `Sum::exact` if `exact_sum`, else `sum`.
  Sum sum_policy() const { return exact_sum ? Sum::exact : sum; }
  /// Indexed sum: the number of nearest patches in the index, for the patch and its rotation
  /// by 180 degrees.
  int max_candidates = 256;
  /// Indexed sum: size of the systematic subsample of the remaining patches (weights scaled
  /// by the inverse sampling rate, an unbiased estimate of the rest of the sum).
  int tail_samples = 4096;
  /// Indexed sum: the dimension of the PCA projection of the descriptors that the index searches.
  int index_dimension = 8;
  /// Passes of the construction: each after the first is the construction over the same
  /// positions with the previous pass's result normals (`project_sample(i).normal`) as the
  /// samples' normals, the user's samples untouched; the passes after the first keep its
  /// fallback scale and noise estimate. The input's normals (estimated from the noisy samples:
  /// 25-27 degrees off at noise 0.5 % of the diagonal) make S_t1, the patches and the
  /// fallback noisy; the result's are far closer to the truth. Measured (user manual, "Passes
  /// over the Result Normals"): two passes on the benchmark's 29 cases at 50k samples, RMS to
  /// the truth -11 % in geometric mean, lower in 26, at 1.8-2.1 x the time; but on the relief
  /// shapes at 10-20k samples +1.2 to +5.1 % (the smooth blob still -27 %). Default 1: the
  /// gain does not hold over sparser samplings; 2 for dense noisy scans.
  int passes = 1;
  /// Evaluation away from the samples (see `Evaluation`; the reconstruction functions default
  /// to `for_meshing()`, which selects `Evaluation::interpolated`).
  Evaluation evaluation = Evaluation::exact;

  /// The defaults with `evaluation = Evaluation::interpolated`: the default of the
  /// reconstruction functions, whose meshers evaluate f_NL millions of times away from the
  /// samples (with `Evaluation::exact`, 25 minutes of meshing for 25 000 samples). The same t0
  /// as the filter's, so that the mesh keeps what `nlpss smooth` recovers.
  static Parameters for_meshing()
  {
    // (Until the Hermite blend of the interpolated evaluation, t0 was 15 s here: at 22 s the
    // coarse spheres offset through the results left the bunny's faces 1.19 x its filtered
    // samples' RMS and grew sheets off the fandisk before the winding-number far field.)
    Parameters p;
    p.evaluation = Evaluation::interpolated;
    return p;
  }

  /// The paper's formulation: eq. (5) on raw displacements, gradient orientation (eq. 7).
  static Parameters paper()
  {
    Parameters p;
    p.orientation = Orientation::gradient;
    p.estimator = Estimator::displacement;
    p.relative_to_coarse = false;
    p.exclusion_radius = Length::absolute(0);
    p.leave_one_out = false;
    p.two_stage = false;
    p.t0 = Length::spacings(15);
    p.t1 = Length::spacings(3);
    return p;
  }

  /// Throws `Invalid_parameter` on non-positive lengths, `t1 >= t0`, `n < 1`, `h <= 0`, `alpha < 0`.
  void validate(double spacing) const
  {
    t0.check_positive("t0");
    if (t1) {
      t1->check_positive("t1");
      if (!(t1->resolve(spacing) < t0.resolve(spacing)))
        throw Invalid_parameter("t1 must be smaller than t0 (t1 = " + std::to_string(t1->resolve(spacing)) +
                                ", t0 = " + std::to_string(t0.resolve(spacing)) + ")");
    }
    if (patch_size) patch_size->check_positive("the patch size l");
    if (coarse_cell && (!(coarse_cell->value >= 0) || !std::isfinite(coarse_cell->value)))
      throw Invalid_parameter("coarse_cell must be finite and >= 0");
    if (patch_resolution < 1 || patch_resolution > 16)
      throw Invalid_parameter("the patch resolution n must be in [1, 16] (got " + std::to_string(patch_resolution) + ")");
    if (h && (!(*h > 0) || !std::isfinite(*h))) throw Invalid_parameter("h must be finite and positive");
    if (!(h_factor > 0) || !std::isfinite(h_factor)) throw Invalid_parameter("h_factor must be finite and positive");
    if (tail_samples < 0) throw Invalid_parameter("tail_samples must be >= 0");
    if (max_candidates < 1) throw Invalid_parameter("max_candidates must be >= 1");
    if (index_dimension < 1) throw Invalid_parameter("index_dimension must be >= 1");
    if (!(second_stage_h_factor > 0) || !std::isfinite(second_stage_h_factor))
      throw Invalid_parameter("second_stage_h_factor must be finite and positive");
    if (!(alpha >= 0) || !std::isfinite(alpha)) throw Invalid_parameter("alpha must be finite and non-negative");
    if (fallback_scale) fallback_scale->check_positive("the fallback scale");
    if (passes < 1 || passes > 8) throw Invalid_parameter("passes must be in [1, 8] (got " + std::to_string(passes) + ")");
    if (exclusion_radius && (!(exclusion_radius->value >= 0) || !std::isfinite(exclusion_radius->value)))
      throw Invalid_parameter("exclusion_radius must be finite and >= 0");
  }
};

} // namespace NLPSS
} // namespace CGAL

#endif
