// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// nlpss: the command-line driver of the package (smooth, reconstruct, enhance, outliers, info).
// Run `nlpss --help`.
#include "nlpss_cli_options.h"
#include "nlpss_cli_io.h"
#include "nlpss_cli_reconstruct.h"

#include <CGAL/APSS_surface_3.h>
#include <CGAL/HPSS_surface_3.h>
#include <CGAL/IMLS_surface_3.h>
#include <CGAL/Non_local_point_set_surface_3.h>
#include <CGAL/RIMLS_surface_3.h>
#include <CGAL/SPSS_surface_3.h>
#include <CGAL/nlpss_point_set_processing.h>
#include <CGAL/point_set_surface_projection.h>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/global_control.h>
#endif

#include <chrono>
#include <iomanip>
#include <memory>
#include <numeric>

using namespace nlpss_cli;
using CT = CGAL::Parallel_if_available_tag;
using Point_with_normal = std::pair<Point, Vector>;

namespace {

std::string fmt(double x)
{
  std::ostringstream s;
  s << std::setprecision(6) << x;
  return s.str();
}

// Adds a double property `name` with one value per sample (in the order of `ps`).
void add_scalar(Point_set& ps, const std::string& name, const std::vector<double>& v)
{
  auto r = ps.add_property_map<double>(name, 0.);
  auto map = r.first;
  std::size_t k = 0;
  for (Point_set::Index i : ps) map[i] = v[k++];
}

std::vector<Point_with_normal> copy_points(const Point_set& ps)
{
  std::vector<Point_with_normal> v;
  v.reserve(ps.size());
  for (Point_set::Index i : ps) v.emplace_back(ps.point(i), ps.normal(i));
  return v;
}

void set_points(Point_set& ps, const std::vector<Point_with_normal>& v)
{
  std::size_t k = 0;
  for (Point_set::Index i : ps) { ps.point(i) = v[k].first; ps.normal(i) = v[k].second; ++k; }
}

auto pwn_np()
{
  return CGAL::parameters::point_map(CGAL::First_of_pair_property_map<Point_with_normal>())
      .normal_map(CGAL::Second_of_pair_property_map<Point_with_normal>());
}

// Projections of every sample onto a local model: positions, normals and m = <p - Pi(p), n>.
template <class LM>
std::vector<Point_with_normal> local_projections(const LM& surface, const Point_set& ps, std::vector<double>& m)
{
  std::vector<Point_with_normal> v = copy_points(ps);
  const std::vector<Point_with_normal> original = v;
  Progress progress("projecting onto the local surface");
  if (!CGAL::project_onto_point_set_surface<CT>(v, surface, pwn_np().callback(progress.callback())))
    throw Interrupted();
  m.resize(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) m[i] = (original[i].first - v[i].first) * v[i].second;
  return v;
}

void keep_only(Point_set& ps, const std::vector<char>& removed)
{
  Point_set kept;
  kept.copy_properties(ps);
  std::size_t k = 0;
  for (Point_set::Index i : ps)
    if (!removed[k++]) kept.insert(ps, i);
  ps = std::move(kept);
}

// The cross-validation scores of a scale selection, one line per candidate.
void print_scores(const CGAL::NLPSS::Scale_selection& sel, double s)
{
  std::cout << "  cross-validation on " << sel.queries << " samples, footprints on the surface at " << fmt(sel.pilot_scale / s)
            << " s, RMS residual to the surface fitted without them:\n";
  const bool in_sample = std::any_of(sel.scores.begin(), sel.scores.end(), [](const auto& c) { return c.self_influence > 0; });
  for (const auto& c : sel.scores) {
    std::cout << "    t = " << std::setw(6) << fmt(c.scale / s) << " s: " << fmt(c.cv_rms) << " (" << fmt(c.cv_rms / s) << " s)";
    if (in_sample) std::cout << ", self-influence " << fmt(c.self_influence) << ", projection error " << fmt(c.error_rms);
    std::cout << (c.scale == sel.scale ? "  <- chosen" : "") << "\n";
  }
  if (in_sample)
    std::cout << "    (ranked by the projection error: (1 - h)^2 (score^2 - sigma^2) + h^2 sigma^2, h the self-influence,\n"
                 "     sigma^2 the lowest score squared; the candidates within a factor 2 of the earlier passes' choice)\n";
  if (sel.automatic && std::none_of(sel.scores.begin(), sel.scores.end(), [&](const auto& c) { return c.scale == sel.scale; }))
    std::cout << "    (the chosen scale is the minimum of a parabola through the three lowest values)\n";
}

// The local model of --local: at --t0, else at the scale chosen by cross-validation.
template <class LM>
LM local_model(const Options& o, const std::shared_ptr<const CGAL::PSS_sample_set_3>& samples,
               CGAL::NLPSS::Scale_selection* selection = nullptr)
{
  const LM model(samples, o.t0 ? *o.t0 : CGAL::NLPSS::Length::spacings(1));
  if (o.t0) return model;
  Progress progress("choosing the scale of the local " + o.op + " by cross-validation");
  const CGAL::NLPSS::Scale_selection sel = CGAL::NLPSS::select_local_scale<CT>(model, {}, 4000, progress.callback());
  progress.finish();
  check_interrupted();
  say("local scale t = " + fmt(sel.scale) + " (" + fmt(sel.scale / samples->average_spacing()) + " s, cross-validated)");
  if (selection) *selection = sel;
  return model.at_scale(CGAL::NLPSS::Length::absolute(sel.scale));
}

// `reconstruct --mesher poisson`: CGAL's Poisson reconstruction of the filtered samples.
int write_poisson_mesh(const Options& o, const std::vector<Point_with_normal>& filtered)
{
  say("meshing the filtered samples with CGAL's Poisson reconstruction (no progress report)");
  const auto t = std::chrono::steady_clock::now();
  Mesh mesh;
  const std::string summary = poisson_mesh(filtered, mesh, o.seed);
  write_mesh(o.out, mesh, o.ascii);
  say("wrote " + o.out + " (" + summary + ", " + fmt(std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count()) + " s)");
  return EXIT_OK;
}

Reconstruction_options mesh_options(const Options& o)
{
  Reconstruction_options r;
  r.seed = o.seed;
  r.mesh_3 = o.mesher == "mesh_3";
  return r;
}

template <class LM>
int run(const Options& o, Point_set& ps, bool had_normals)
{
  using NL = CGAL::Non_local_point_set_surface_3<K, LM, CT>;
  std::shared_ptr<const CGAL::PSS_sample_set_3> samples;
  try {
    // Normals estimated here are already oriented (read_input); given ones are checked.
    if (o.reorient && had_normals)
      samples = std::make_shared<const CGAL::PSS_sample_set_3>(
          ps, CGAL::NLPSS::parameters::reorient_normals(true).point_map(ps.point_map()).normal_map(ps.normal_map()));
    else
      samples = std::make_shared<const CGAL::PSS_sample_set_3>(ps, ps.parameters());
  } catch (const CGAL::NLPSS::Inconsistent_normal_orientation& e) {
    throw Runtime_error("'" + o.in + "': " + e.finding() + "; give --reorient to re-orient them (mst_orient_normals), or orient them first");
  } catch (const CGAL::NLPSS::Invalid_point_set& e) {
    throw Runtime_error("'" + o.in + "': " + e.what());
  }
  if (samples->normals_reoriented())
    say("re-oriented the normals of '" + o.in + "' (mst_orient_normals, " +
        std::to_string(CGAL::PSS_sample_set_3::reorientation_neighbors) + " neighbours) as --reorient asks: " +
        fmt(100 * samples->normal_orientation_disagreement()) + "% of the close neighbour pairs now have opposite normals");
  const double s = samples->average_spacing();
  CGAL::NLPSS::Parameters prm = make_parameters(o);
  if (o.h) prm.h = o.h->resolve(s);
  if (!o.local) {
    try { prm.validate(s); } catch (const CGAL::NLPSS::Invalid_parameter& e) { throw Usage_error(e.what()); }
    if (o.similarity_to && *o.similarity_to >= (long long)samples->size())
      throw Usage_error("--similarity-to " + std::to_string(*o.similarity_to) + ": there are only " +
                        std::to_string(samples->size()) + " samples");
  }
  const std::size_t N = samples->size();

  // ---- info -----------------------------------------------------------------------------
  if (o.command == "info") {
    const auto& lo = samples->bbox_min();
    const auto& hi = samples->bbox_max();
    std::cout << "file:               " << o.in << "\n"
              << "samples:            " << N << "\n"
              << "normals:            " << (had_normals ? (samples->normals_reoriented() ? "present (re-oriented here)" : "present") : "absent (estimated and oriented here)") << "\n"
              << "orientation check:  " << fmt(100 * samples->normal_orientation_disagreement())
              << "% of the close neighbour pairs have opposite normals (at most "
              << fmt(100 * CGAL::PSS_sample_set_3::maximum_normal_orientation_disagreement) << "% accepted)\n"
              << "properties:         ";
    for (const auto& name : ps.properties()) std::cout << name << " ";
    std::cout << "\n"
              << "bbox:               [" << fmt(lo.x()) << ", " << fmt(hi.x()) << "] x [" << fmt(lo.y()) << ", " << fmt(hi.y())
              << "] x [" << fmt(lo.z()) << ", " << fmt(hi.z()) << "]\n"
              << "bbox diagonal:      " << fmt(samples->bbox_diagonal()) << "\n"
              << "average spacing s:  " << fmt(s) << "\n"
              << "operator:           " << o.op << (o.local ? " (local)" : " (non-local)") << "\n";
    if (o.local) {
      CGAL::NLPSS::Scale_selection sel;
      const LM surface = local_model<LM>(o, samples, &sel);
      std::cout << "t:                  " << fmt(surface.scale()) << " (" << fmt(surface.scale() / s) << " s, "
                << (o.t0 ? "given" : "cross-validated") << ")\n";
      if (!o.t0) print_scores(sel, s);
      std::cout.flush();
      return EXIT_OK;
    }
    std::cout << "t0:                 " << fmt(prm.t0.resolve(s)) << " (" << fmt(prm.t0.resolve(s) / s) << " s)\n";
    Progress progress("building the NLPSS");
    const NL op(samples, prm, progress.callback());
    progress.finish();
    std::cout << "t1:                 " << fmt(op.t1()) << " (" << fmt(op.t1() / s) << " s, "
              << (prm.t1 ? std::string("given")
                         : "automatic: " + fmt(CGAL::NLPSS::Parameters::automatic_t1_per_noise) + " x the noise " +
                               fmt(op.fallback_scale_selection().prediction_rms) + " (the fallback's cross-validated prediction error), in [" +
                               fmt(CGAL::NLPSS::Parameters::automatic_t1_minimum) + " s, t0 / 2]")
              << ")\n"
              << "coarse cells:       "
              << (op.coarse_cell_side() > 0
                      ? fmt(op.coarse_cell_side()) + " (" + fmt(op.coarse_cell_side() / s) + " s, " +
                            (prm.coarse_cell ? std::string("given")
                                             : op.coarse_cell_side() > prm.t0.resolve(s) / CGAL::NLPSS::Parameters::default_coarse_cells_per_t0
                                                   ? std::string("twice the noise, more than t0 / 7.5")
                                                   : std::string("t0 / 7.5")) +
                            "; S_t0 over " + std::to_string(op.coarse_surface().samples().size()) + " representatives)"
                      : std::string("none (S_t0 over the samples)"))
              << "\n"
              << "patch size l:       " << fmt(op.patch_size()) << " (" << fmt(op.patch_size() / s) << " s)\n"
              << "patch resolution n: " << op.patch_resolution() << " (" << (2 * op.patch_resolution() + 1) << "x"
              << (2 * op.patch_resolution() + 1) << " values)\n"
              << "h:                  " << fmt(op.h()) << (o.h ? "" : " (automatic)") << "\n"
              << "alpha:              " << fmt(prm.alpha) << "\n"
              << "passes:             " << prm.passes << (prm.passes > 1 ? " (each after the first over the previous pass's result normals)" : "") << "\n"
              << "noise estimate:     " << fmt(op.estimated_sample_noise()) << " (" << fmt(op.estimated_sample_noise() / s)
              << " s, " << fmt(100 * op.estimated_sample_noise() / samples->bbox_diagonal()) << "% of the diagonal)\n";
    const CGAL::NLPSS::Scale_selection& sel = op.fallback_scale_selection();
    std::cout << "fallback scale t_f:  " << fmt(sel.scale) << " (" << fmt(sel.scale / s) << " s, "
              << (sel.automatic ? "cross-validated" : "given") << "; the local " << o.op
              << " where no similar patch is found)\n";
    print_scores(sel, s);
    double lam = 0;
    for (std::size_t i = 0; i < N; ++i) lam += op.confidence(i);
    std::cout << "non-local share:    " << fmt(lam / double(N)) << " (mean lambda over the samples; 0 is the local model)\n";
    std::cout.flush();
    return EXIT_OK;
  }

  // ---- the local model alone --------------------------------------------------------------
  if (o.local) {
    const LM surface = local_model<LM>(o, samples);
    if (o.command == "reconstruct" && o.mesher != "poisson") {
      Mesh mesh;
      Progress progress("meshing the local surface");
      const std::string summary = reconstruct_mesh(Any_surface(surface, surface.scale()), mesh, mesh_options(o), progress);
      progress.finish();
      write_mesh(o.out, mesh, o.ascii);
      say("wrote " + o.out + " (" + summary + ", " + fmt(progress.seconds()) + " s)");
      return EXIT_OK;
    }
    std::vector<double> m;
    std::vector<Point_with_normal> proj = local_projections(surface, ps, m);
    if (o.command == "reconstruct") return write_poisson_mesh(o, proj);
    std::vector<double> score(N);
    for (std::size_t i = 0; i < N; ++i) score[i] = std::abs(m[i]);
    if (o.command == "smooth") {
      set_points(ps, proj);
    } else if (o.command == "enhance") {
      // Pi^t0(p) + beta m(p) n^t0: the local analogue of eq. (12).
      for (std::size_t i = 0; i < N; ++i) proj[i].first = proj[i].first + (*o.beta * m[i]) * proj[i].second;
      set_points(ps, proj);
    } else if (o.command == "outliers") {
      if (o.remove) {
        keep_only(ps, CGAL::NLPSS::select_outliers(score, o.percent ? *o.percent : (o.fmax ? 100. : 10.), o.fmax ? o.fmax->resolve(s) : 0.));
      } else {
        add_scalar(ps, "outlier_score", score);
      }
    }
    if (o.scalars && !(o.command == "outliers" && o.remove)) {
      add_scalar(ps, "m", m);
      if (!(o.command == "outliers")) add_scalar(ps, "outlier_score", score);
    }
    write_point_set(o.out, ps, o.ascii);
    say("wrote " + o.out + " (" + std::to_string(ps.size()) + " samples)");
    return EXIT_OK;
  }

  // ---- non-local ----------------------------------------------------------------------------
  // One bar per command: smooth and enhance read the construction's results at the samples
  // after it (about 0.1 % of its time), reconstruct's meshing phase has its own bar.
  const bool projects = o.command == "smooth" || o.command == "enhance" || (o.command == "reconstruct" && o.mesher == "poisson");
  Progress build_progress(o.command == "enhance" ? "enhancing" : projects ? "smoothing" : "building the NLPSS");
  const double build_share = projects ? CGAL::NLPSS::construction_progress_share : 1.0;
  const auto progress_between = [&build_progress](double a, double b) {
    return std::function<bool(double)>([&build_progress, a, b](double f) { return build_progress(a + (b - a) * f); });
  };
  std::optional<NL> op;
  try {
    op.emplace(samples, prm, progress_between(0, build_share));
  } catch (const CGAL::NLPSS::Operation_cancelled&) {
    throw Interrupted();
  } catch (const CGAL::NLPSS::Invalid_parameter& e) {
    throw Usage_error(e.what());
  }
  const std::string built = "NLPSS over " + std::to_string(N) + " samples: s = " + fmt(s) + ", t0 = " + fmt(op->t0()) +
                            ", t1 = " + fmt(op->t1()) + ", l = " + fmt(op->patch_size()) + ", n = " +
                            std::to_string(op->patch_resolution()) + ", h = " + fmt(op->h()) + " (" + fmt(build_progress.seconds()) + " s)";
  if (!projects) {
    build_progress.finish();
    say(built);
  }

  if (o.command == "reconstruct" && o.mesher != "poisson") {
    Mesh mesh;
    Progress progress("meshing the NLPSS");
    const std::string summary = reconstruct_mesh(Any_surface(*op, op->t0()), mesh, mesh_options(o), progress);
    progress.finish();
    write_mesh(o.out, mesh, o.ascii);
    say("wrote " + o.out + " (" + summary + ", " + fmt(progress.seconds()) + " s)");
    return EXIT_OK;
  }

  // Per-sample scalars are taken before the samples move (they describe the input).
  std::vector<double> score, m, mnl, lambda;
  if (o.command == "outliers" || o.scalars) {
    m.resize(N);
    mnl.resize(N);
    lambda.resize(N);
    score.resize(N);
    for (std::size_t i = 0; i < N; ++i) {
      m[i] = op->displacement(i);
      mnl[i] = op->non_local_displacement(i);
      lambda[i] = op->confidence(i);
      score[i] = std::abs(op->value_at_sample(i));  // eq. (13), as nlpss_outlier_scores()
    }
  }
  std::vector<double> similarity;
  if (o.similarity_to) similarity = op->weights_of_sample(std::size_t(*o.similarity_to));

  if (o.command == "smooth" || o.command == "enhance" || o.command == "reconstruct") {
    std::vector<Point_with_normal> v = copy_points(ps);
    const auto rest = progress_between(build_share, 1);
    const CGAL::NLPSS::Point_set_processing_result done =
        o.command != "enhance" ? CGAL::nlpss_smooth_point_set<CT>(v, *op, pwn_np().callback(rest))
                              : CGAL::nlpss_enhance_point_set<CT>(v, *op, *o.beta, pwn_np().callback(rest));
    if (!done) throw Interrupted();
    build_progress.finish();
    say(built);
    set_points(ps, v);
    if (done.held_back() > 0) {
      const double bound = (o.command == "smooth" ? 1.0 : std::max(1.0, std::abs(*o.beta))) * done.t0;
      std::string why;
      if (done.held_back_far) why += std::to_string(done.held_back_far) + " would have moved farther than " + fmt(bound) + " (" +
                                     (o.command == "smooth" ? "t0" : "max(1, |beta|) t0") + ")";
      if (done.held_back_not_finite)
        why += std::string(why.empty() ? "" : ", ") + std::to_string(done.held_back_not_finite) + " had no finite result";
      say("held back " + std::to_string(done.held_back()) + " of " + std::to_string(N) + " samples at their input position: " + why +
          " (isolated outliers or stray layers; 'nlpss outliers --remove' first)");
    }
    if (o.command == "reconstruct") return write_poisson_mesh(o, v);
  }
  std::vector<char> removed;
  if (o.command == "outliers") {
    if (o.remove) removed = CGAL::NLPSS::select_outliers(score, o.percent ? *o.percent : (o.fmax ? 100. : 10.), o.fmax ? o.fmax->resolve(s) : 0.);
    else add_scalar(ps, "outlier_score", score);
  }
  if (o.scalars) {
    add_scalar(ps, "m", m);
    add_scalar(ps, "m_nl", mnl);
    add_scalar(ps, "confidence", lambda);
    if (o.command != "outliers" || o.remove) add_scalar(ps, "outlier_score", score);
  }
  if (!similarity.empty()) add_scalar(ps, "similarity", similarity);
  if (!removed.empty()) {
    const std::size_t r = std::size_t(std::count(removed.begin(), removed.end(), 1));
    keep_only(ps, removed);
    say("removed " + std::to_string(r) + " outliers of " + std::to_string(N) + " samples");
  }
  check_interrupted();
  write_point_set(o.out, ps, o.ascii);
  say("wrote " + o.out + " (" + std::to_string(ps.size()) + " samples)");
  return EXIT_OK;
}

// --render of a point set: the mesh of a 3 s APSS over the output's samples, as the benchmark's
// renderings are made (scripts/render_cases.sh): shaded faces show the relief that unshaded
// point sprites hide. The mesh is a temporary file.
void render_point_set(const Options& o, const Point_set& ps)
{
  Mesh mesh;
  try {
    const auto samples = std::make_shared<const CGAL::PSS_sample_set_3>(ps, ps.parameters());
    const CGAL::APSS_surface_3<K> apss(samples, CGAL::NLPSS::Length::spacings(3));
    Progress progress("meshing for the rendering");
    Reconstruction_options r;
    r.seed = o.seed;
    reconstruct_mesh(Any_surface(apss, apss.scale()), mesh, r, progress);
  } catch (const CGAL::NLPSS::Invalid_point_set& e) {
    throw Runtime_error("--render: no surface over '" + o.out + "': " + e.what());
  }
  const fs::path tmp = fs::temp_directory_path() / ("nlpss_render_" + std::to_string(::getpid()) + ".ply");
  write_mesh(tmp.string(), mesh, false);
  try {
    render(tmp.string(), o.render);
  } catch (...) {
    fs::remove(tmp);
    throw;
  }
  fs::remove(tmp);
}

int dispatch(const Options& o, Point_set& ps, bool had_normals)
{
  if (o.op == "spss") return run<CGAL::SPSS_surface_3<K>>(o, ps, had_normals);
  if (o.op == "imls") return run<CGAL::IMLS_surface_3<K>>(o, ps, had_normals);
  if (o.op == "rimls") return run<CGAL::RIMLS_surface_3<K>>(o, ps, had_normals);
  if (o.op == "hpss") return run<CGAL::HPSS_surface_3<K>>(o, ps, had_normals);
  return run<CGAL::APSS_surface_3<K>>(o, ps, had_normals);
}

} // namespace

int main(int argc, char** argv)
{
  install_sigint_handler();
  Options o;
  try {
    o = parse(argc, argv);
    if (o.help) {
      std::cout << (o.command.empty() ? std::string(program_help()) : command_help(o.command));
      return EXIT_OK;
    }
    quiet_flag() = o.quiet;
    if (!o.out.empty()) {
      const std::string e = lower_extension(o.out);
      if (o.command == "reconstruct" && e != ".off" && e != ".ply" && e != ".obj")
        throw Usage_error("MESH '" + o.out + "': unknown extension '" + e + "' (.off, .ply or .obj)");
      if (o.command != "reconstruct" && e != ".ply") throw Usage_error("OUT '" + o.out + "' must be a .ply file");
    }
    if (!o.out.empty()) check_output(o, o.out);
    if (!o.render.empty()) {
      if (lower_extension(o.render) != ".png") throw Usage_error("--render '" + o.render + "' must be a .png file");
      check_output(o, o.render);
    }
#ifdef CGAL_LINKED_WITH_TBB
    std::unique_ptr<tbb::global_control> threads;
    if (o.threads > 0)
      threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, std::size_t(o.threads));
#endif
    if (o.local && (o.t1 || o.patch_size || o.patch_resolution || o.h || o.alpha || o.fallback_scale || o.passes || o.similarity_to))
      say("--local: t1 and the non-local options are ignored");

    Point_set ps;
    bool had_normals = true;
    read_input(o.in, ps, had_normals);
    const int rc = dispatch(o, ps, had_normals);
    if (rc == EXIT_OK && !o.render.empty()) {
      if (o.command == "reconstruct") render(o.out, o.render);
      else render_point_set(o, ps);
    }
    return rc;
  } catch (const Usage_error& e) {
    std::cerr << "nlpss: error: " << e.what() << std::endl;
    return EXIT_USAGE;
  } catch (const Interrupted&) {
    std::cerr << "\nnlpss: interrupted; nothing was written" << std::endl;
    return EXIT_INTERRUPTED;
  } catch (const CGAL::NLPSS::Operation_cancelled&) {
    std::cerr << "\nnlpss: interrupted; nothing was written" << std::endl;
    return EXIT_INTERRUPTED;
  } catch (const CGAL::NLPSS::Invalid_point_set& e) {
    std::cerr << "nlpss: error: '" << o.in << "': " << e.what() << std::endl;
    return EXIT_RUNTIME;
  } catch (const CGAL::NLPSS::Invalid_parameter& e) {
    std::cerr << "nlpss: error: " << e.what() << std::endl;
    return EXIT_USAGE;
  } catch (const Runtime_error& e) {
    std::cerr << "nlpss: error: " << e.what() << std::endl;
    return EXIT_RUNTIME;
  } catch (const std::bad_alloc&) {
    std::cerr << "nlpss: error: out of memory" << std::endl;
    return EXIT_RUNTIME;
  } catch (const std::exception& e) {
    std::cerr << "nlpss: error: " << e.what() << std::endl;
    return EXIT_RUNTIME;
  }
}
