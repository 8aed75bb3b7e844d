// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_NON_LOCAL_POINT_SET_SURFACE_3_H
#define CGAL_NON_LOCAL_POINT_SET_SURFACE_3_H

#include <CGAL/APSS_surface_3.h>
#include <CGAL/NLPSS/Scale_selection.h>
#include <CGAL/NLPSS/parameters.h>
#include <CGAL/NLPSS/internal/Height_field_normal.h>
#include <CGAL/NLPSS/internal/parallel_for.h>
#include <CGAL/NLPSS/internal/Non_local_sum.h>
#include <CGAL/NLPSS/internal/Patch_descriptor.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

namespace CGAL {
namespace NLPSS {

/// \ingroup PkgNLPSSRef
/// The value, normal and non-local terms of f_NL at a point.
struct NLPSS_evaluation
{
  double value = 0;            ///< f_NL(x): eq. (11) blended with the fallback (see `confidence`)
  Vector3 normal = Vector3::UnitZ();  ///< the normal of the result (n^t0 blended with the fallback's)
  Vector3 base_point = Vector3::Zero(); ///< Pi^t0(x)
  Vector3 base_normal = Vector3::UnitZ(); ///< n^t0 at Pi^t0(x)
  double coarse_value = 0;     ///< f^t0(x) = <x - Pi^t0(x), n^t0>
  double displacement = 0;     ///< m_NL(x) of eq.\ (5): the non-local mean alone
  /// lambda = W / (W + alpha M): the share of the non-local term, W the sum of the similarity
  /// weights, M the kernel mass of the fallback (the local model at the fallback scale).
  double confidence = 1;
  unsigned flags = 0;          ///< `NLPSS::PSS_flag` bits of the coarse projection
};

} // namespace NLPSS

/*!
\ingroup PkgNLPSSRef
\brief Non-local point set surface (Guillemot, Almansa and Boubekeur 2012) over a local model.

A coarse local surface S_t0 gives a smooth base; the samples' displacements from it are
denoised by a mean over <em>all</em> samples weighted by the similarity of rotation-normalised
height patches sampled on S_t0's tangent plane from the fine surface S_t1:

- eq. (4): m(p_i) = <p_i - Pi^t0(p_i), n^t0(Pi^t0(p_i))>;
- eq. (6): M_x(i, j) = f^t1(x_ij), x_ij on the tangent plane of S_t0 at Pi^t0(x);
- eq. (7): rotation of the grid about n^t0 (see `NLPSS::Orientation`);
- eq. (8): d(y, z) = ||M_y - M_z|| / (2n + 1);
- eq. (9): w_NL = exp(-d^2 / h^2) / Z;
- eq. (11): f_NL(x) = f^t0(x) - sum_i w(x, p_i) m_i;
- eq. (10): Pi_NL(x) = Pi^t0(x) + m_NL(x) n^t0.

Where the non-local weights are weak the result boils down to the local model (paper,
abstract (ii) and section III.C): with W the sum of the similarity weights and M the mass of
the local kernel at the fallback scale t_f at x (at a sample: the sample), lambda = W / (W + alpha M) and
f(x) = lambda f_NL(x) + (1 - lambda) f^t_f(x), Pi(x) = lambda Pi_NL(x) + (1 - lambda) Pi^t_f(x).
alpha M counts the fallback's samples as perfectly similar patches (the paper's
alpha Z_t w_t); t_f is chosen by cross-validation (`NLPSS::Scale_selection`), so that a clean
input keeps the detail that the local model at a small scale keeps, and a noisy one gets the
local model at its best scale where nothing is similar. Like S_t0, the fallback fits cell
representatives of the samples (cubes in the proportion of S_t0's cells to t0, at most twice
the noise, the fallback's cross-validated prediction error) where a cell is at least a spacing
(clean input keeps the samples).

The descriptor is taken at x* = Pi^t0(x), so Pi_NL(x) is a single step and idempotent
(moving along n^t0 does not change x*); the fallback kernel's mass M at x itself, as the
paper's spatial kernel: where S_t0 is off the data (thin parts at a large t0) M at x* is small
and trusted the non-local term there (doc/benchmarks.md, twenty-seventh run). How the sums run over the
samples is `NLPSS::Parameters::sum`; away from the samples f_NL can be blended from the
construction's results at the nearest samples, for fast meshing (`NLPSS::Parameters::evaluation`).

The object is immutable after construction, cheap to copy (shared state) and its const
member functions are thread safe.

\tparam GeomTraits a model of `Kernel`.
\tparam LocalModel a model of `LocalPointSetSurface_3` (default APSS, as in the paper).
\tparam ConcurrencyTag parallelism of the construction (`CGAL::Parallel_if_available_tag` by default).
*/
template <class GeomTraits, class LocalModel = APSS_surface_3<GeomTraits>,
          class ConcurrencyTag = Parallel_if_available_tag>
class Non_local_point_set_surface_3
{
public:
  using Geom_traits = GeomTraits;                      ///< the kernel
  using FT = typename GeomTraits::FT;                  ///< its number type
  using Point_3 = typename GeomTraits::Point_3;        ///< its point type
  using Vector_3 = typename GeomTraits::Vector_3;      ///< its vector type
  using Local_model = LocalModel;                      ///< the local model of S_t0, S_t1 and the fallback
  using Vector3 = NLPSS::Vector3;                      ///< the double-precision vector of the computations
  using Callback = NLPSS::internal::Callback;          ///< progress in [0, 1]; returning false cancels

  /*!
  Builds the operator over shared samples: projects every sample onto S_t0 and computes its
  patch descriptor (the costly part; parallel under `ConcurrencyTag`).
  \throws NLPSS::Invalid_parameter on inconsistent parameters.
  \throws NLPSS::Operation_cancelled if `callback` returned false.
  */
  Non_local_point_set_surface_3(std::shared_ptr<const PSS_sample_set_3> samples,
                                const NLPSS::Parameters& prm = NLPSS::Parameters(),
                                const Callback& callback = Callback())
    : m(built(std::move(samples), prm, callback))
  {}

  /// Builds from a range with named parameters `point_map`, `normal_map`, `callback` and
  /// `NLPSS::parameters::reorient_normals()` (see `PSS_sample_set_3`).
  template <class PointRange, class NamedParameters = parameters::Default_named_parameters>
  Non_local_point_set_surface_3(const PointRange& points, const NLPSS::Parameters& prm,
                                const NamedParameters& np = parameters::default_values())
    : Non_local_point_set_surface_3(std::make_shared<const PSS_sample_set_3>(points, np), prm,
                                    parameters::choose_parameter(parameters::get_parameter(np, internal_np::callback),
                                                                 Callback()))
  {}

  // ---- access ---------------------------------------------------------------------
  /// The samples, as given (their normals too: the passes after the first run over copies,
  /// see `NLPSS::Parameters::passes`).
  const PSS_sample_set_3& samples() const { return *m->input; }
  /// The samples, shared.
  const std::shared_ptr<const PSS_sample_set_3>& sample_set() const { return m->input; }
  /// The samples the last pass ran over: the given ones with the previous pass's result
  /// normals (`samples()` after one pass).
  const PSS_sample_set_3& last_pass_samples() const { return *m->samples; }
  /// The parameters the operator was built with.
  const NLPSS::Parameters& parameters() const { return m->prm; }
  /// The coarse surface S_t0.
  const LocalModel& coarse_surface() const { return m->coarse; }
  /// The fine surface S_t1 of the patch values.
  const LocalModel& fine_surface() const { return m->fine; }
  /// The side of the cells S_t0 is fitted over (absolute; see `Parameters::coarse_cell`): by
  /// default the larger of t0 / 7.5 and twice the noise estimate; 0 if S_t0 is fitted over the
  /// samples themselves.
  double coarse_cell_side() const { return m->cell_of.empty() ? 0.0 : m->coarse_cell_side; }
  /// The coarse scale t0 (absolute).
  double t0() const { return m->coarse.scale(); }
  /// The fine scale t1 (absolute).
  double t1() const { return m->fine.scale(); }
  /// The patch side l (absolute).
  double patch_size() const { return m->patches.side(); }
  /// Radius around Pi^t0(x) without non-local weight (see `NLPSS::Parameters::exclusion_radius`).
  double exclusion_radius() const { return m->exclusion; }
  /// The patch resolution n: (2n + 1)^2 values per patch.
  int patch_resolution() const { return m->patches.resolution(); }
  /// The similarity h in use (given, or `h_factor * sqrt(2) * estimated_patch_noise()`).
  double h() const { return m->h; }
  /// The local model the result boils down to where no similar patch is found (over cell
  /// representatives of the samples on noisy input, see the class documentation).
  const LocalModel& fallback_surface() const { return m->fallback; }
  /// How its scale was chosen (the cross-validation scores), or scored if it was given.
  const NLPSS::Scale_selection& fallback_scale_selection() const { return m->fallback_selection; }
  /// Robust estimate of the noise of one patch value: 1.4826 median |f^t1(p_i)| (MAD of the
  /// samples' residuals to S_t1) times the kernel's variance reduction sqrt(sum w^2)/sum w.
  double estimated_patch_noise() const { return m->sigma_patch; }
  /// Estimated noise of the samples (MAD of their residuals to S_t1, before averaging).
  double estimated_sample_noise() const { return m->sigma_sample; }
  /// m(p_i) of eq. (4).
  double displacement(std::size_t i) const { return m->disp[m->internal[i]]; }
  /// Pi^t0(p_i), the base point of sample i.
  const Vector3& base_point(std::size_t i) const { return m->base[m->internal[i]]; }
  /// n^t0 at the base point of sample i.
  const Vector3& base_normal(std::size_t i) const { return m->base_n[m->internal[i]]; }
  /// The descriptor of sample i (P = (2n+1)^2 values, row-major in the rotated frame).
  std::vector<float> descriptor(std::size_t i) const
  {
    std::vector<float> d(m->P);
    m->sample_descriptor(m->desc, m->internal[i], d.data());
    return d;
  }

  // ---- the surface ----------------------------------------------------------------
  /// f_NL(x) (eq. 11, blended with the fallback) and its terms.
  /// NaN (all terms), flagged `NLPSS::NOT_CONVERGED`, at a NaN or infinite x.
  NLPSS::NLPSS_evaluation evaluate_non_local(const Vector3& x) const
  {
    if (!x.allFinite()) return State::undefined_evaluation();
    NLPSS::NLPSS_evaluation e = m->interpolated ? m->interpolated_evaluation(x) : exact_evaluation(x);
    if (!std::isfinite(e.value)) {  // so far away that the squared distances overflow
      const unsigned flags = e.flags;
      e = State::undefined_evaluation();
      e.flags |= flags;
    }
    return e;
  }

  /// Model of the local-surface interface: value f_NL(x) and normal n^t0.
  NLPSS::PSS_evaluation evaluate(const Vector3& x) const
  {
    const NLPSS::NLPSS_evaluation e = evaluate_non_local(x);
    NLPSS::PSS_evaluation r;
    r.value = e.value;
    r.normal = e.normal;
    r.flags = e.flags;
    return r;
  }

  /// Pi_NL(x) = Pi^t0(x) + m_NL(x) n^t0 (eq. 10), blended with the fallback's projection,
  /// and the normal of the result surface there (see `project_sample()`).
  NLPSS::PSS_projection project(const Vector3& x) const
  {
    const NLPSS::NLPSS_evaluation e = evaluate_non_local(x);
    NLPSS::PSS_projection r;
    r.point = e.base_point + e.displacement * e.base_normal;
    r.normal = e.normal;
    r.flags = e.flags;
    r.iterations = 1;
    if (e.confidence < 1) {
      const NLPSS::PSS_projection f = m->fallback_projection(x, e.base_point);  // as in the construction
      r.point = e.confidence * r.point + (1 - e.confidence) * f.point;
      r.flags |= f.flags;
    }
    r.normal = NLPSS::internal::height_field_normal(*m->result_grid, r.point, r.normal);
    return r;
  }

  /// The result at sample i, computed by the construction (equal to `project(point(i))` with
  /// `Evaluation::exact`, but for the normal's orientation). Its normal is that of the surface
  /// through the results: the slope of a quadratic height field fitted to the results within
  /// t1 of it, in the frame of n^t0 (or of its blend with the fallback's normal; n^t0 alone
  /// ignores the relief that the displacements put back), oriented like the sample's normal
  /// (n^t0, which orients f, can point out of the part that S_t0 merges a thin part into).
  NLPSS::PSS_projection project_sample(std::size_t user_index) const
  {
    const std::size_t i = m->internal[user_index];
    NLPSS::PSS_projection r;
    r.point = m->result[i];
    r.normal = m->oriented_result_normal(user_index);
    r.flags = m->base_flags[i];
    r.iterations = 1;
    return r;
  }
  /// m_NL(p_i), the non-local mean alone (eq. 5).
  double non_local_displacement(std::size_t i) const { return m->mnl[m->internal[i]]; }
  /// The share lambda of the non-local term in the result at sample i (1 - lambda is the
  /// fallback's).
  double confidence(std::size_t i) const { return m->lambda[m->internal[i]]; }
  /// f(p_i), the signed distance from p_i to the result: lambda (m(p_i) - m_NL(p_i)) +
  /// (1 - lambda) f^t_f(p_i). The outlier score of eq.\ (13) is its absolute value.
  double value_at_sample(std::size_t user_index) const
  {
    const std::size_t i = m->internal[user_index];
    return m->lambda[i] * (m->disp[i] - m->mnl[i]) + (1 - m->lambda[i]) * m->fb_value[i];
  }

  /// The normalised similarity weights w_NL(p_i, p_j) of all samples j for sample i (paper Fig. 4).
  std::vector<double> weights_of_sample(std::size_t user_index) const
  {
    const std::size_t i = m->internal[user_index];
    std::vector<double> w;
    std::vector<float> q(m->P);
    const bool two = m->prm.two_stage;
    m->sample_descriptor(two ? m->desc2 : m->desc, i, q.data());
    NLPSS::internal::Exact_sum(m->sum_data(two ? m->desc2 : m->desc, two ? m->inv_h2_second : m->inv_h2)).weights(q.data(), m->base[i], w);
    double s = 0;
    for (double x : w) s += x;
    std::vector<double> r(w.size());
    for (std::size_t j = 0; j < w.size(); ++j) r[j] = w[m->internal[j]] / s;
    return r;
  }

  // ---- kernel-typed interface ---------------------------------------------------
  /// The implicit function f(p) (see `evaluate()`), as CGAL's `ImplicitFunction` expects it.
  FT operator()(const Point_3& p) const { return FT(evaluate(to_vector3(p)).value); }
  /// The projection of p (see `project(const Vector3&)`).
  Point_3 project(const Point_3& p) const { const Vector3 q = project(to_vector3(p)).point; return Point_3(q.x(), q.y(), q.z()); }
  /// p in double precision.
  static Vector3 to_vector3(const Point_3& p) { return NLPSS::to_vector3(p); }

private:
  // f_NL(x) by eq. (11) at x: a coarse projection, a patch and a non-local sum.
  NLPSS::NLPSS_evaluation exact_evaluation(const Vector3& x) const
  {
    NLPSS::NLPSS_evaluation e;
    const NLPSS::PSS_projection c = m->coarse.project(x);
    if (!c.point.allFinite()) return State::undefined_evaluation();
    e.flags = c.flags;
    e.base_point = c.point;
    e.base_normal = e.normal = c.normal;
    e.coarse_value = (x - c.point).dot(c.normal);
    thread_local std::vector<float> d, q;
    d.resize(m->P);
    q.resize(m->P);
    const NLPSS::Neighbor nn = m->work->nearest(x);
    if (nn.second == 0 && m->prm.two_stage) {
      // At a sample, its own (leave-one-out) stage-one descriptor, as in project_sample().
      m->sample_descriptor(m->desc2, nn.first, q.data());
    } else {
      {
        const typename State::Left_out guard(*m, m->prm.leave_one_out && nn.second == 0 ? std::size_t(nn.first) : std::size_t(-1));
        m->patches.compute(c.point, c.normal, d.data(), 1);
      }
      m->final_descriptor(d.data(), c.point, q.data());
    }
    const NLPSS::Weighted_sum sum = m->final_sum(q.data(), c.point, nn.second == 0 ? std::size_t(nn.first) : NLPSS::internal::Non_local_sum::no_sample);
    e.displacement = sum.mean();
    e.confidence = m->confidence(sum.weight, x);
    e.value = e.coarse_value - e.displacement;  // eq. (11)
    if (e.confidence < 1) {
      const NLPSS::PSS_evaluation f = m->fallback.evaluate(x);
      e.value = e.confidence * e.value + (1 - e.confidence) * f.value;
      e.normal = m->blend_normals(e.confidence, c.normal, f.normal);
    }
    return e;
  }

  // The operator's parts, in the order the construction computes them:
  //   base      eq. (4): Pi^t0(p_i), n^t0, m(p_i) for every sample (the coarse surface);
  //   patches   eq. (6)-(8): the descriptors of the samples (Patch_descriptor);
  //   selection the fallback's scale and the noise (Scale_selection), h;
  //   stage one eq. (9) on the descriptors: the denoised descriptors (a Non_local_sum);
  //   stage two eq. (9), (5) on the denoised descriptors: m_NL(p_i) (another Non_local_sum);
  //   result    eq. (10) blended with the fallback: Pi(p_i).
  struct State
  {
    std::shared_ptr<const PSS_sample_set_3> input;    // the user's samples
    std::shared_ptr<const PSS_sample_set_3> samples;  // the pass's: the user's positions and masses
    NLPSS::Parameters prm;
    // The samples in a spatial order (`PSS_sample_set_3::spatially_ordered()`), which the
    // models and every per-sample array below use; internal[i] is the position of the user's
    // sample i there.
    std::shared_ptr<const PSS_sample_set_3> work;
    std::vector<std::uint32_t> internal;
    // With S_t0 over cell representatives: the representative of every sample and the sum of
    // every cell's normals (to leave a sample out of its cell); empty without cells.
    std::vector<std::uint32_t> cell_of;
    std::vector<Vector3> cell_normal_sum;
    // The same for S_t1 over cell representatives (see fine_over_cells()).
    std::vector<std::uint32_t> fine_cell_of;
    std::vector<Vector3> fine_cell_normal_sum;
    double coarse_cell_side;  // the side of S_t0's cells (see widen_coarse_cells())
    LocalModel coarse, fine, fallback;
    std::optional<LocalModel> fine_for_noise;  // S_t1 over the cells of its proportion, where fine_over_cells() widened them
    NLPSS::internal::Patch_descriptor<LocalModel> patches;
    NLPSS::Scale_selection fallback_selection;
    std::optional<NLPSS::Scale_selection> given_selection;  // the previous pass's
    int P = 25;
    std::size_t N = 0;
    double h = 0, inv_h2 = 0, inv_h2_second = 0, sigma_patch = 0, sigma_sample = 0;
    double alpha = 0, exclusion = 0;
    bool interpolated = false;
    std::vector<Vector3> base, base_n;
    std::vector<unsigned> base_flags;
    std::vector<double> disp;    // m(p_i), eq. (4)
    std::vector<double> value;   // the averaged value: m(p_i) or -M_i(0,0)
    std::vector<float> desc;     // the descriptors, P x N (structure of arrays)
    std::vector<float> desc2;    // the stage-one denoised descriptors (two-stage estimator)
    std::shared_ptr<const NLPSS::internal::Fixed_radius_grid> exclusion_grid;  // of the sums' exclusion balls
    std::unique_ptr<NLPSS::internal::Non_local_sum> stage1, stage2;  // stage2 null with one stage
    std::vector<double> mnl;     // m_NL(p_i), the non-local mean (eq. 5)
    std::vector<double> lambda;  // its share in the result
    std::vector<double> fb_value;  // <p_i - Pi^t_f(p_i), n^t_f>
    std::vector<Vector3> result, result_n;  // the result at the samples and its normal
    std::shared_ptr<const NLPSS::internal::Fixed_radius_grid> result_grid;  // the results, at the normals' radius
    // Evaluation::interpolated: the coarse primitive at every base point (with the results
    // and their normals, the terms of the blend).
    std::vector<NLPSS::internal::Algebraic_sphere> base_fit;

    static const std::shared_ptr<const PSS_sample_set_3>& checked(const std::shared_ptr<const PSS_sample_set_3>& s, const NLPSS::Parameters& p)
    {
      if (!s) throw NLPSS::Invalid_parameter("null sample set");
      p.validate(s->average_spacing());
      return s;
    }
    static double patch_side(const NLPSS::Parameters& p, const LocalModel& fine, const LocalModel& coarse)
    {
      return p.patch_size ? p.patch_size->resolve(fine.samples().average_spacing()) : coarse.scale() / 3;
    }
    // The side of S_t0's cells before the noise is known: `coarse_cell`, by default t0 / 7.5.
    static double initial_coarse_cell(const NLPSS::Parameters& p, double spacing)
    {
      const double t0 = p.t0.resolve(spacing);
      return p.coarse_cell ? p.coarse_cell->resolve(spacing) : t0 / NLPSS::Parameters::default_coarse_cells_per_t0;
    }
    // The side of the cells of a fit at `scale`: S_t0's in proportion to the scale (the
    // fallback's), or S_t0's before widen_coarse_cells() (S_t1's).
    double cell_side(double scale) const { return coarse_cell_side * (scale / coarse.scale()); }
    double initial_cell_side(double scale) const
    {
      return initial_coarse_cell(prm, work->average_spacing()) * (scale / coarse.scale());
    }
    // The cell representatives of side `cell` that a surface is fitted over, or null (then
    // over the samples).
    static std::shared_ptr<const PSS_sample_set_3> usable_cells(const PSS_sample_set_3& S, double cell,
                                                                std::vector<std::uint32_t>* cell_of = nullptr,
                                                                std::vector<Vector3>* normal_sums = nullptr)
    {
      return PSS_sample_set_3::cell_representatives_if_usable(S, cell, NLPSS::internal::min_cell_representatives, cell_of,
                                                               normal_sums);
    }
    // The samples S_t0 is fitted to: the representatives of cells of side `cell`, or the samples
    // themselves if the cells are 0 or too few representatives remain.
    static std::shared_ptr<const PSS_sample_set_3> coarse_samples(const std::shared_ptr<const PSS_sample_set_3>& s,
                                                                  double cell,
                                                                  std::vector<std::uint32_t>& cell_of,
                                                                  std::vector<Vector3>& normal_sums)
    {
      auto r = usable_cells(*s, cell, &cell_of, &normal_sums);
      return r ? r : s;
    }
    // Sample i (of `work`) left out of the fits of the calling thread: of those over the
    // samples, and of those of S_t0 and S_t1 over cell representatives (its cell without it:
    // with it, the patch values of p_i keep its noise through its cell, RMS +2.6 % at cells of
    // t0 / 4).
    class Left_out
    {
    public:
      Left_out(const State& s, std::size_t i) : m_guard(*s.work, i)
      {
        if (i == std::size_t(-1)) return;
        if (!s.cell_of.empty()) m_coarse_cell.emplace(downdate(s, s.coarse.samples(), s.cell_of, s.cell_normal_sum, i));
        if (!s.fine_cell_of.empty()) m_fine_cell.emplace(downdate(s, s.fine.samples(), s.fine_cell_of, s.fine_cell_normal_sum, i));
      }

    private:
      static NLPSS::internal::Cell_downdate downdate(const State& s, const PSS_sample_set_3& cells,
                                                     const std::vector<std::uint32_t>& cell_of,
                                                     const std::vector<Vector3>& normal_sums, std::size_t i)
      {
        const std::uint32_t c = cell_of[i];
        return NLPSS::internal::cell_without(cells, c, normal_sums[c], s.work->point(i), s.work->normal(i));
      }
      typename LocalModel::Leave_out m_guard;
      std::optional<NLPSS::internal::Cell_downdate_context> m_coarse_cell, m_fine_cell;
    };

    State(std::shared_ptr<const PSS_sample_set_3> s, const NLPSS::Parameters& p)
      : samples(std::move(s)), prm(p), work(PSS_sample_set_3::spatially_ordered(*checked(samples, p))),
        internal(inverse(samples->spatial_order())),
        coarse_cell_side(initial_coarse_cell(p, work->average_spacing())),
        coarse(coarse_samples(work, coarse_cell_side, cell_of, cell_normal_sum), NLPSS::Length::absolute(p.t0.resolve(work->average_spacing()))),
        fine(work, p.t1 ? *p.t1 : NLPSS::Length::spacings(NLPSS::Parameters::automatic_t1_minimum)), fallback(fine),
        patches(coarse, fine, p, patch_side(p, fine, coarse))
    {
      P = patches.size();
      N = samples->size();
      alpha = p.alpha;
      interpolated = p.evaluation == NLPSS::Evaluation::interpolated;
      coarse.set_projection_tolerance(projection_tolerance * coarse.scale());
    }
    // Pi^t0 and the fallback's projections stop once an iteration moves less than 1e-3 of
    // their scale. Measured at 413k noisy samples (t0 = 15 s): 3.5 iterations instead of 5.7
    // for 1e-5, the base point within 1.0e-5 (RMS along the normal) of the converged one
    // (the result's RMS error is 1.1e-3: 0.005 % more in quadrature); the coarse stage
    // 61 -> 41 s.
    static constexpr double projection_tolerance = 1e-3;
    // The radius of the candidate pools of a sample's fits, in units of their scale: more than
    // the projections' own pools (1.25 t), so that those are not searched again.
    static constexpr double sample_pool_radius = 1.3;

    // The coarse fits of the calling thread search one candidate pool around p while it lives.
    class Coarse_pool
    {
    public:
      Coarse_pool(const State& s, const Vector3& p) : m_context(s.coarse.samples(), filled(s, p)) {}

    private:
      static const NLPSS::internal::Neighbor_pool& filled(const State& s, const Vector3& p)
      {
        thread_local NLPSS::internal::Neighbor_pool pool;
        thread_local std::vector<NLPSS::Neighbor> found;
        pool.fill(s.coarse.samples(), p, sample_pool_radius * s.coarse.scale(), found);
        return pool;
      }
      NLPSS::internal::Fit_context m_context;
    };

    // The result normal at the user's sample i oriented like the sample's normal: n^t0, which
    // orients the result's, points out of the part that S_t0 merges a thin part into, not out
    // of the sample's sheet (at t0 = 22 s, 50k samples, against the jet normals: the elephant
    // at sigma 1 % 9.6 % of the samples, at 0.25 % 0.19 %, the ridged torus at 0.5 % 2.5 %;
    // a second pass over them unflipped: the elephant at 1 % RMS +7 %).
    Vector3 oriented_result_normal(std::size_t user_index) const
    {
      const Vector3& n = result_n[internal[user_index]];
      return n.dot(samples->normal(user_index)) < 0 ? Vector3(-n) : n;
    }
    // The samples with the result normals (in the order of the samples), for the next pass.
    std::shared_ptr<const PSS_sample_set_3> with_result_normals() const
    {
      std::vector<Vector3> n(N);
      std::vector<double> mass(N);
      for (std::size_t i = 0; i < N; ++i) {
        n[i] = oriented_result_normal(i);
        mass[i] = samples->mass(i);
      }
      if (std::all_of(mass.begin(), mass.end(), [](double x) { return x == 1; }))
        return std::make_shared<const PSS_sample_set_3>(samples->points(), std::move(n));
      return std::make_shared<const PSS_sample_set_3>(samples->points(), std::move(n), std::move(mass));
    }

    static std::vector<std::uint32_t> inverse(const std::vector<std::uint32_t>& order)
    {
      std::vector<std::uint32_t> r(order.size());
      for (std::size_t k = 0; k < order.size(); ++k) r[order[k]] = std::uint32_t(k);
      return r;
    }

    NLPSS::internal::Sum_data sum_data(const std::vector<float>& D, double ih2) const
    {
      NLPSS::internal::Sum_data d;
      d.inv_h2 = ih2;
      d.values = value.data();
      d.descriptors = &D;
      d.N = N;
      d.P = P;
      d.rotations = patches.compares_rotations();
      d.samples = work.get();
      d.exclusion = exclusion;
      d.exclusion_grid = exclusion_grid;
      return d;
    }

    void build(const Callback& user_cb)
    {
      // The selection's share is predicted before t1 and t_f are known and the rest after; the
      // two predictions can differ by a rounding, and the bar must never go back.
      double shown = 0;
      const Callback cb = user_cb ? Callback([&](double f) { shown = (std::max)(shown, f); return user_cb(shown); }) : Callback();
      base.resize(N); base_n.resize(N); base_flags.resize(N); disp.resize(N); value.resize(N);
      desc.assign(std::size_t(P) * N, 0.f);
      if (interpolated) base_fit.resize(N);
      const PSS_sample_set_3& S = *work;  // in spatial order: the loops run in it
      // The fallback's scale and the noise first: the automatic t1 follows the noise. The
      // selection's share of the progress is predicted before t1 and t_f are known, and kept.
      const NLPSS::internal::Stage_callbacks before(cb, predicted_stage_costs());
      select_fallback(before[select_stage]);
      widen_coarse_cells();
      fallback_over_cells();
      if (!prm.t1)
        fine = fine.at_scale(NLPSS::Length::absolute(
            NLPSS::Parameters::automatic_t1(fallback_selection.prediction_rms, S.average_spacing(), coarse.scale())));
      fine_over_cells();  // after the fallback, which was chosen among scales of fits over the samples
      exclusion = prm.exclusion_radius ? prm.exclusion_radius->resolve(S.average_spacing())
                                       : fine.scale() + patches.side() / std::sqrt(2.0);
      const NLPSS::internal::Stage_callbacks stage(cb, predicted_stage_costs(before.end(select_stage)));
      if (!stage.done(select_stage)) throw NLPSS::Operation_cancelled();
      const bool ok = NLPSS::internal::parallel_for<ConcurrencyTag>(
          N,
          [&](std::size_t i) {
            // One search of the coarse samples for the projection's iterations and the
            // leave-one-out fit at its end (within the noise of p_i, far less than t0 / 4).
            const Coarse_pool pooled(*this, S.point(i));
            const NLPSS::PSS_projection c = coarse.project(S.point(i));
            base[i] = c.point;
            base_n[i] = c.normal;
            base_flags[i] = c.flags;
            disp[i] = (S.point(i) - c.point).dot(c.normal);  // eq. (4)
            if (interpolated) {
              unsigned fit_flags = 0;
              base_fit[i] = coarse.primitive(c.point, fit_flags);
            }
            // Leave-one-out patch values: with p_i inside its own S_t1 fits, descriptors
            // similar to D_i would select samples whose displacement noise resembles p_i's
            // and the non-local mean would reproduce the noise. The coarse primitive that the
            // values are relative to is fitted without p_i as well (with p_i, reusing the
            // projection's last fit: RMS +4.4 % on the dimpled sphere at 50k), while Pi^t0(p_i)
            // keeps p_i (projected without it: +2.5 %).
            const Left_out guard(*this, prm.leave_one_out ? i : std::size_t(-1));
            patches.compute(c.point, c.normal, &desc[i], N);
            const int centre = P / 2;
            value[i] = prm.estimator == NLPSS::Estimator::displacement ? disp[i] : -double(desc[std::size_t(centre) * N + i]);
          },
          stage[coarse_stage]);
      if (!ok) throw NLPSS::Operation_cancelled();
      estimate_noise();
      h = prm.h ? *prm.h : prm.h_factor * std::sqrt(2.0) * sigma_patch;
      if (!(h > 0)) h = 1e-6 * S.average_spacing();  // noise-free input: only identical patches match
      inv_h2 = 1 / (h * h);
      if (exclusion > 0) exclusion_grid = std::make_shared<const NLPSS::internal::Fixed_radius_grid>(S, exclusion);
      stage1 = NLPSS::internal::make_non_local_sum(sum_data(desc, inv_h2), prm);
      if (prm.two_stage) {
        const double h2 = prm.second_stage_h_factor * h;
        inv_h2_second = 1 / (h2 * h2);
        desc2.assign(std::size_t(P) * N, 0.f);
        const bool ok2 = NLPSS::internal::parallel_for<ConcurrencyTag>(
            stage1->block_count(), [&](std::size_t b) { stage1->block_mean_descriptors(b, base.data(), desc2.data()); },
            stage[first_sum_stage]);
        if (!ok2) throw NLPSS::Operation_cancelled();
        stage2 = NLPSS::internal::make_non_local_sum(sum_data(desc2, inv_h2_second), prm);
      }
      // The result at every sample: the non-local mean (eq. 5, 10) blended with the fallback.
      const NLPSS::internal::Non_local_sum& last = prm.two_stage ? *stage2 : *stage1;
      std::vector<NLPSS::Weighted_sum> sums(N);
      if (!NLPSS::internal::parallel_for<ConcurrencyTag>(
              last.block_count(), [&](std::size_t b) { last.block_sums(b, base.data(), sums.data()); },
              stage[final_sum_stage]))
        throw NLPSS::Operation_cancelled();
      mnl.resize(N); lambda.resize(N); fb_value.resize(N); result.resize(N); result_n.resize(N);
      const bool ok3 = NLPSS::internal::parallel_for<ConcurrencyTag>(
          N,
          [&](std::size_t i) {
            // One search for the fallback's kernel mass at the sample and its projection.
            thread_local NLPSS::internal::Neighbor_pool pool;
            thread_local std::vector<NLPSS::Neighbor> found;
            const PSS_sample_set_3& F = fallback.samples();
            pool.fill(F, S.point(i), sample_pool_radius * fallback.scale(), found);
            NLPSS::internal::Fit_context pooled(F, pool);
            mnl[i] = sums[i].mean();
            lambda[i] = confidence(sums[i].weight, S.point(i));
            result[i] = base[i] + mnl[i] * base_n[i];  // eq. (10)
            result_n[i] = base_n[i];
            fb_value[i] = 0;
            if (lambda[i] < 1) {
              const NLPSS::PSS_projection f = fallback_projection(S.point(i), base[i]);
              fb_value[i] = (S.point(i) - f.point).dot(f.normal);
              result[i] = lambda[i] * result[i] + (1 - lambda[i]) * f.point;
              result_n[i] = blend_normals(lambda[i], base_n[i], f.normal);
            }
          },
          stage[blend_stage]);
      if (!ok3) throw NLPSS::Operation_cancelled();
      // The normals of the result surface, at the fine scale (the scale of the relief the
      // patches see) up to 3 s: the results are denoised, and where the noise makes t1 larger
      // a fit over it rounds the relief (ridged torus, sigma 0.5 %: 18.9 degrees at 3 s, 22.7
      // at the automatic t1 = 5.1 s).
      const double normal_radius = (std::min)(fine.scale(), NLPSS::Parameters::automatic_t1_minimum * S.average_spacing());
      result_grid = std::make_shared<const NLPSS::internal::Fixed_radius_grid>(result, S.bbox_min(), normal_radius);
      if (!NLPSS::internal::parallel_for<ConcurrencyTag>(
              N, [&](std::size_t i) { result_n[i] = NLPSS::internal::height_field_normal(*result_grid, result[i], result_n[i]); },
              stage[normal_stage]))
        throw NLPSS::Operation_cancelled();
      if (cb && !cb(1.0)) throw NLPSS::Operation_cancelled();
    }

    // Progress: the predicted cost of each stage of build(), once t1 and the fallback's scale
    // are known (microseconds on the reference machine, 2 threads; only their ratios matter).
    // Fitted to the stage times of seven runs, 50k-362k samples (four procedural shapes at
    // sigma 0.25-0.5 %, a noise-free one, the merged bunny range scans), checked at P = 49,
    // t0 = 15 s, one thread and the exact and indexed sums (doc/benchmarks.md, fourteenth run):
    // the coarse stage's 25 fine fits per sample grow with (t1 / s)^2, the blend's fallback
    // fits with (t_f / s)^2, the clustered sums cost a bounded amount per sample, the exact
    // ones O(N^2 P). Known miss: on noise-free input the clustered sums are 4-8x cheaper than
    // predicted (every patch alike: whole nodes).
    enum Stage { select_stage, coarse_stage, first_sum_stage, final_sum_stage, blend_stage, normal_stage, stage_count };
    // The selection's predicted share of a pass.
    double predicted_selection_share() const
    {
      const std::vector<double> c = predicted_stage_costs();
      double total = 0;
      for (const double x : c) total += x;
      return total > 0 ? c[select_stage] / total : 0.0;
    }
    // With `select_share` in (0, 1), the selection's cost is set to that share of the total.
    std::vector<double> predicted_stage_costs(double select_share = 0) const
    {
      const double n = double(N), p = double(P), sp = work->average_spacing();
      const double t1 = fine.scale() / sp, tf = fallback.scale() / sp;
      auto sum_cost = [&](double per_sample, double per_pair) {
        switch (prm.sum_policy()) {
        case NLPSS::Sum::exact: return per_pair * p * n * n;
        case NLPSS::Sum::indexed: return 8 * per_sample * n;  // 50k samples: 8.5x the clustered
        case NLPSS::Sum::clustered: break;
        }
        return per_sample * n;
      };
      std::vector<double> c(stage_count);
      // select_local_scale() scores a fixed number of queries at scales in spacings: about
      // constant in N but for the normals of all samples (doc/benchmarks.md, twenty-fifth run).
      c[select_stage] = given_selection ? 0.0 : 1.7e6 + 4 * n;
      c[coarse_stage] = n * (7 + 0.031 * p * t1 * t1);
      c[first_sum_stage] = prm.two_stage ? sum_cost(14 + 0.56 * p, 5.3e-4) : 0.0;
      c[final_sum_stage] = sum_cost(7 + 0.44 * p, 2.0e-4);
      c[blend_stage] = alpha > 0 ? n * (1 + 0.07 * tf * tf) : 0.1 * n;
      c[normal_stage] = n;
      if (select_share > 0 && select_share < 1) {
        double rest = 0;
        for (std::size_t k = select_stage + 1; k < c.size(); ++k) rest += c[k];
        c[select_stage] = select_share / (1 - select_share) * rest;
      }
      return c;
    }

    // The descriptor that the final sum compares, for a point that is not a sample: its own
    // (one stage) or its stage-one denoised descriptor.
    void final_descriptor(const float* q, const Vector3& c, float* out) const
    {
      if (prm.two_stage) stage1->mean_descriptor(q, c, out);
      else std::copy(q, q + P, out);
    }
    // The sums of eq. (5) for the final descriptor q at base point c.
    NLPSS::Weighted_sum final_sum(const float* q, const Vector3& c,
                                  std::size_t sample = NLPSS::internal::Non_local_sum::no_sample) const
    {
      return (prm.two_stage ? stage2 : stage1)->sum(q, c, sample);
    }

    // The fallback's scale: select_local_scale()'s choice among its default candidates, 2 to
    // 32 average spacings (ratio sqrt 2): the automatic local model (up to 22.6 s until the
    // twenty-seventh run of doc/benchmarks.md, where the smooth blob's scores still fell at
    // 22.6 s), or the given scale scored by it. Its queries'
    // footprints are on the local model, not on S_t0: over S_t0's (until the twenty-fifth run
    // of doc/benchmarks.md) the choice and the noise estimate followed t0 where S_t0 blurs thin
    // parts (the elephant at 1 %, t0 = 9 / 15 / 22 / 32 s: t_f 7.0 / 4.5 / 5.2 / 7.2 s, the
    // noise estimate 1.0 / 1.2 / 1.8 / 2.4 sigma, RMS 0.00340 / 0.00419 / 0.00430 / 0.00310;
    // with the local model's t_f = 7.0 s and noise 1.04 sigma at every t0: 0.00340 / 0.00308 /
    // 0.00315 / 0.00318).
    void select_fallback(const NLPSS::internal::Callback& cb)
    {
      const PSS_sample_set_3& S = *work;
      std::vector<double> candidates;  // empty: the selection's own, as for the local models
      if (prm.fallback_scale) candidates.push_back(prm.fallback_scale->resolve(S.average_spacing()));
      fallback_selection = given_selection ? *given_selection
                                           : NLPSS::select_local_scale<ConcurrencyTag>(fine, candidates, fallback_queries, cb);
      fallback = fine.at_scale(NLPSS::Length::absolute(fallback_selection.scale));
      fallback.set_projection_tolerance(projection_tolerance * fallback.scale());
    }
    static constexpr std::size_t fallback_queries = 4000;

    // The fallback over cell representatives (after widen_coarse_cells(): in proportion to S_t0's).
    void fallback_over_cells()
    {
      const PSS_sample_set_3& S = *work;
      const double tf = fallback.scale();
      // Over cell representatives in the proportion of S_t0's cells to t0, at most twice the
      // noise, where a cell is at least a spacing: the blend projects every sample whose
      // confidence is below 1 onto the fallback, and at a large candidate scale (22.6 s)
      // its fits ran over thousands of samples (blob, 413k samples: the blend 18.6 -> 8.7 s,
      // RMS -0.09 %). The mean of a cell lies about c^2 / (12 R) inside a surface of radius R
      // (S_t0's displacements make up for it, the fallback's result would not): for c <= 2 sigma
      // that is sigma^2 / (3 R), added in quadrature to an error of about sigma / 10 (+0.2 % at
      // sigma = R / 60). The noise: the cross-validated prediction error at t_f (sigma where
      // the fallback smooths noise; about 0 on clean input, which keeps the samples: exact on a
      // sphere). (sigma_sample, the residual to S_t1, is 2.4-6 times smaller than the noise.)
      const double sp = S.average_spacing();
      const double cell = (std::min)(cell_side(tf), 2 * fallback_selection.prediction_rms);
      if (!cell_of.empty() && cell >= sp)
        if (auto reps = usable_cells(S, cell)) fallback = fine.over(reps, tf);
      fallback.set_projection_tolerance(projection_tolerance * fallback.scale());
    }

    // S_t0's cells at least twice the noise, unless `coarse_cell` is given: smaller cubes cut
    // the noise band across the surface into layers, and the fits ran over as many times more
    // representatives, each the mean of fewer samples. At 413k samples at sigma 0.5 % (sigma
    // 3.7 noise-free spacings, t0 / 7.5 = 1.1 sigma at t0 = 15 s) S_t0's representatives were
    // 0.48 times the samples (0.20 at 2 sigma) and the construction took 48.0 s (38.9 s, RMS
    // -0.4 %; on five shapes 1.19-1.40x as fast; doc/benchmarks.md, twenty-first run). The mean of a cell of side c lies about
    // c^2 / (12 R) inside a surface of radius R: sigma^2 / (3 R) at 2 sigma, which the
    // displacements make up for. The noise is the fallback's cross-validated prediction error,
    // whose footprints were on S_t0 over the first cells. The fallback's cells follow
    // (cell_side()), S_t1's are widened apart (fine_over_cells()): its residuals are the noise
    // estimate that h is calibrated on, and with h from cells of twice the side h grew by 10 %
    // (413k: the spheres -1.3 to -2.2 %, the ridged torus +2.3 %): h is for the data to decide
    // (the automatic-scale issue), not for the cells.
    void widen_coarse_cells()
    {
      const double c = 2 * fallback_selection.prediction_rms;
      if (prm.coarse_cell || cell_of.empty() || !(c > coarse_cell_side)) return;
      std::vector<std::uint32_t> co;
      std::vector<Vector3> sums;
      auto reps = coarse_samples(work, c, co, sums);
      if (co.empty()) return;
      coarse = coarse.over(reps, coarse.scale());
      coarse.set_projection_tolerance(projection_tolerance * coarse.scale());
      cell_of.swap(co);
      cell_normal_sum.swap(sums);
      coarse_cell_side = c;
    }

    // S_t1 over cell representatives of twice the side of S_t0's in proportion to the scale
    // (t1 / 3.75 by default) where they are a quarter fewer than the samples: the automatic
    // t1 follows the noise, and at 413k noisy samples (t1 = 7.5 s at t0 = 15 s) the 25 fine
    // fits of every patch ran over about 400 samples each. Measured there (dimpled sphere,
    // sigma 0.5 %): cells of t1 / 7.5 are 0.89 times as many as the samples (not used), of
    // t1 / 3.75 0.57 times (0.48 with cells split by normal cones): the construction 80.3 ->
    // 73.1 s side by side, RMS -0.4 %; of t1 / 2.5 0.32 times, RMS -1.2 %, not measurably
    // faster. Cells of less than half a spacing are not tried (at
    // t1 = 3 s, the default on clean input, they are 0.8 s).
    // Where these cells are used, they are widened to 1.5 times the noise (unless `coarse_cell`
    // is given): where t1 is capped at t0 / 2 (413k samples at t0 = 15 s: t1 = 7.5 s, 5 sigma-hat
    // would be 9 s) cubes of t1 / 3.75 = 2 s cut a noise band of sigma-hat = 1.8 s into layers,
    // as S_t0's did (widen_coarse_cells()). h stays calibrated on the residuals to S_t1 over
    // the cells of its proportion (fine_for_noise): with h from the wider cells' residuals,
    // or from those of a fit over the samples, h moved by 2-3 % and the RMS with it. Measured
    // (doc/benchmarks.md, twenty-second run): bumpy sphere, 413k, t0 = 15 s: 198 229 -> 132 268
    // representatives, the construction 39.6 -> 36.3 s, RMS -0.5 %; the 29 cases at 50k
    // within -0.19 / +0.60 % (13 unchanged); at twice the noise 32.5 s, but the ridged torus
    // +1.2 % (its crests).
    void fine_over_cells()
    {
      const PSS_sample_set_3& S = *work;
      const double sp = S.average_spacing(), t1 = fine.scale();
      const double cell = fine_cell_factor * initial_cell_side(t1);
      if (cell_of.empty() || !(cell >= 0.5 * sp)) return;
      auto reps = usable_cells(S, cell, &fine_cell_of, &fine_cell_normal_sum);
      if (!reps || 4 * reps->size() > 3 * S.size()) {
        fine_cell_of.clear();
        fine_cell_normal_sum.clear();
        return;
      }
      fine = fine.over(reps, t1);
      const double wide = fine_cell_noise_factor * fallback_selection.prediction_rms;
      if (prm.coarse_cell || !(wide > cell)) return;
      std::vector<std::uint32_t> co;
      std::vector<Vector3> sums;
      // Where the wider cells are too few, the first ones stay.
      if (auto wide_reps = usable_cells(S, wide, &co, &sums)) {
        fine_for_noise.emplace(fine);
        fine = fine.over(wide_reps, t1);
        fine_cell_of.swap(co);
        fine_cell_normal_sum.swap(sums);
      }
    }
    static constexpr double fine_cell_factor = 2;
    static constexpr double fine_cell_noise_factor = 1.5;

    // lambda = W / (W + alpha M), M the fallback kernel's mass at c, the point evaluated or
    // the sample (paper section III.C).
    double confidence(double W, const Vector3& c) const
    {
      if (!(alpha > 0)) return 1.0;
      if (!(W > 0)) return 0.0;
      thread_local std::vector<NLPSS::Neighbor> nb;
      const double r = fallback.scale(), r2 = r * r;
      const PSS_sample_set_3& F = fallback.samples();
      NLPSS::internal::samples_within(F, c, r, nb);
      double M = 0;
      for (const auto& q : nb) M += F.mass(q.first) * NLPSS::internal::pss_weight(q.second / r2);
      return W / (W + alpha * M);
    }

    // The fallback's projection of x, started at the base point Pi^t0(x) (0.5 iterations fewer
    // than from x), and again from x where it landed farther than 3 sigma-hat from x: where S_t0
    // merges parts that lie close together (thin parts of the elephant at t0 = 22 s) the base
    // point can be nearer another part, and a projection started there converged onto it: 1.4 %
    // of the elephant's samples at 50k and sigma 1 % ended farther than 6 sigma from the point
    // they were drawn at (the local model: 0.008 %), which the RMS to the truth does not see.
    // Starting at x always removes them too but costs 5.4 % of the 413k construction; this wins
    // back about half of that (doc/benchmarks.md, twenty-sixth and twenty-seventh runs).
    NLPSS::PSS_projection fallback_projection(const Vector3& x, const Vector3& base_point) const
    {
      const NLPSS::PSS_projection f = fallback.project(x, &base_point);
      const double far = fallback_landing_factor * fallback_selection.prediction_rms;
      if (f.point.allFinite() && !((f.point - x).squaredNorm() > far * far)) return f;
      return fallback.project(x);
    }
    static constexpr double fallback_landing_factor = 3;

    static Vector3 blend_normals(double lambda, const Vector3& a, const Vector3& b)
    {
      const Vector3 v = lambda * a + (1 - lambda) * b;
      const double len = v.norm();
      return len > 1e-12 ? Vector3(v / len) : a;
    }

    // Evaluation::interpolated: f_NL(x) = sum_j w_j t_j(x) / sum_j w_j over the 8 samples
    // nearest to x, w_j = (1 - d_j^2 / d_8^2)^2 (zero for the 8th: continuous in x), t_j the
    // signed distance to the sphere through the result r_j with the result normal there and
    // the curvature of the coarse primitive s_j fitted at Pi^t0(p_j): a Hermite blend, so the
    // zero set between the samples follows the slope of the relief the results recovered. (The
    // coarse spheres offset through r_j, sum_j w_j (s_j(x) - h_j), keep n^t0 between the
    // samples: on the bunny at t0 = 22 s their faces were 1.19 x the filtered samples' RMS and
    // got worse with finer meshes; doc/benchmarks.md, twenty-third run.) f^t0 is the same blend
    // of the s_j, and m_NL the difference: no projection per evaluation.
    NLPSS::NLPSS_evaluation interpolated_evaluation(const Vector3& x) const
    {
      thread_local std::vector<NLPSS::Neighbor> nb;
      work->k_nearest(x, interpolation_neighbors, nb);
      double sw = 0, sd = 0, st = 0;
      Vector3 n = Vector3::Zero(), nt = Vector3::Zero();
      unsigned flags = 0;
      const bool found = NLPSS::internal::blend_nearest(nb, [&](std::uint32_t j, double w) {
        const NLPSS::internal::Algebraic_sphere& s = base_fit[j];
        const NLPSS::internal::Algebraic_sphere t =
            NLPSS::internal::Algebraic_sphere::tangent_at(result[j], result_n[j], s.u4, s.scale);
        sw += w;
        sd += w * s.distance(x);
        st += w * t.distance(x);
        n += w * s.normal(x);
        nt += w * t.normal(x);
        flags |= base_flags[j];
      });
      if (!found) return undefined_evaluation();
      NLPSS::NLPSS_evaluation e;
      e.flags = flags;
      e.coarse_value = sd / sw;
      e.value = st / sw;
      e.displacement = e.coarse_value - e.value;
      const double len = n.norm(), len_t = nt.norm();
      e.base_normal = len > 1e-12 ? Vector3(n / len) : base_n[nb.front().first];
      e.normal = len_t > 1e-12 ? Vector3(nt / len_t) : e.base_normal;
      e.base_point = x - e.coarse_value * e.base_normal;
      return e;
    }
    static NLPSS::NLPSS_evaluation undefined_evaluation()
    {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      NLPSS::NLPSS_evaluation e;
      e.value = e.coarse_value = e.displacement = e.confidence = nan;
      e.normal = e.base_normal = e.base_point = Vector3::Constant(nan);
      e.flags = NLPSS::NOT_CONVERGED;
      return e;
    }
    // 8: 12, 16 and 24 neighbours smooth f more and the meshers then place fewer vertices
    // (face RMS 1.6 % more at 24, dimpled sphere, 50k); the evaluation costs 2.6 -> 5 us.
    static constexpr std::size_t interpolation_neighbors = 8;

    // The MAD of the samples' residuals to S_t1 on up to 50000 samples: on 4000 the
    // estimate's own spread moved h, and the RMS of the result on the dimpled sphere at 50k by
    // 1 %, with the choice of the samples.
    void estimate_noise()
    {
      const PSS_sample_set_3& S = *work;
      const std::vector<std::size_t> at = spread_samples(50000);
      std::vector<double> res(at.size()), reduction(at.size(), -1);
      NLPSS::internal::parallel_for<ConcurrencyTag>(at.size(), [&](std::size_t k) {
        const std::size_t i = at[k];
        res[k] = std::abs((fine_for_noise ? *fine_for_noise : fine).evaluate(S.point(i)).value);
        thread_local std::vector<NLPSS::Neighbor> nb;
        NLPSS::internal::samples_within(S, S.point(i), fine.scale(), nb);
        double sw = 0, sw2 = 0;
        for (const auto& q : nb) {
          const double w = NLPSS::internal::pss_weight(q.second / (fine.scale() * fine.scale()));
          sw += w; sw2 += w * w;
        }
        if (sw > 0) reduction[k] = std::sqrt(sw2) / sw;
      });
      double r = 0;
      std::size_t count = 0;
      for (const double x : reduction) if (x >= 0) { r += x; ++count; }
      std::nth_element(res.begin(), res.begin() + res.size() / 2, res.end());
      sigma_sample = 1.4826 * res[res.size() / 2];
      sigma_patch = sigma_sample * (count ? r / count : 1.0);
    }

    std::vector<std::size_t> spread_samples(std::size_t count) const { return NLPSS::internal::spread_samples(*work, count); }

    // The descriptor of sample i, contiguous.
    void sample_descriptor(const std::vector<float>& D, std::size_t i, float* out) const
    {
      for (int k = 0; k < P; ++k) out[k] = D[std::size_t(k) * N + i];
    }
  };

  // The passes of the construction (`NLPSS::Parameters::passes`): each after the first over
  // the given positions with the previous pass's result normals, and with its fallback scale
  // and noise estimate (`fallback_scale_selection()`): chosen again over the result normals,
  // on the 29 cases at 50k the RMS differed by -0.6 / +1.1 % (the bunny at 1 %) and the
  // selection is about a third of a pass there (doc/benchmarks.md, thirtieth run).
  static std::shared_ptr<State> built(std::shared_ptr<const PSS_sample_set_3> input, const NLPSS::Parameters& prm,
                                      const Callback& callback)
  {
    State::checked(input, prm);
    std::vector<double> costs(std::size_t(prm.passes), 1.0);  // the passes' shares of the bar
    std::shared_ptr<const PSS_sample_set_3> over = input;
    std::optional<NLPSS::Scale_selection> selection;
    std::shared_ptr<State> s;
    for (std::size_t k = 0; k < costs.size(); ++k) {
      if (s) {
        over = s->with_result_normals();
        selection = s->fallback_selection;
        s.reset();  // one pass's state at a time
      }
      s = std::make_shared<State>(over, prm);
      s->given_selection = selection;
      if (k == 0)
        for (std::size_t j = 1; j < costs.size(); ++j) costs[j] = 1 - s->predicted_selection_share();
      s->build(NLPSS::internal::Stage_callbacks(callback, costs)[k]);
    }
    s->input = std::move(input);
    return s;
  }

  std::shared_ptr<State> m;
};

} // namespace CGAL

#endif
