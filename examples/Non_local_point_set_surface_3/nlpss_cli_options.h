// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Command-line parsing of the `nlpss` driver: subcommands, options, help texts, exit codes.
#ifndef NLPSS_CLI_OPTIONS_H
#define NLPSS_CLI_OPTIONS_H

#include <CGAL/NLPSS/parameters.h>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace nlpss_cli {

/// Exit codes (documented in `nlpss --help` and README.md).
enum Exit_code : int {
  EXIT_OK = 0,
  EXIT_RUNTIME = 1,    // unreadable / malformed / empty input, no surface, orientation failed, unwritable output
  EXIT_USAGE = 2,      // unknown subcommand or option, invalid value, existing OUT without --force
  EXIT_INTERRUPTED = 130
};

/// A usage error: exit code 2.
struct Usage_error : std::runtime_error { using std::runtime_error::runtime_error; };
/// A data or run-time error: exit code 1.
struct Runtime_error : std::runtime_error { using std::runtime_error::runtime_error; };
/// Interrupted by SIGINT (the library callback returned false): exit code 130.
struct Interrupted : std::runtime_error { Interrupted() : std::runtime_error("interrupted") {} };

struct Options
{
  std::string command;
  std::string in, out;
  bool help = false;
  // Model and scales.
  std::string op = "apss";
  bool local = false;
  std::optional<CGAL::NLPSS::Length> t0, t1, patch_size, h, fallback_scale;
  std::optional<int> patch_resolution;
  std::optional<double> alpha;
  std::optional<int> passes;
  bool exact = false;
  // The non-local sums (CGAL::NLPSS::Sum): exact, indexed or clustered (the default).
  std::string sum = "clustered";
  // Re-orient the given normals (CGAL::NLPSS::parameters::reorient_normals).
  bool reorient = false;
  // reconstruct: how f_NL is evaluated off the samples (CGAL::NLPSS::Evaluation).
  std::string evaluation = "interpolated";
  // Run.
  int threads = 0;
  std::uint64_t seed = 0;
  bool force = false, quiet = false;
  // Output.
  bool ascii = false, scalars = false;
  std::optional<long long> similarity_to;
  std::string render;
  // enhance
  std::optional<double> beta;
  // outliers
  std::optional<CGAL::NLPSS::Length> fmax;
  std::optional<double> percent;
  bool remove = false;
  // reconstruct
  std::string mesher = "mesh_3";
};

inline const char* program_help()
{
  return
"nlpss - Non-Local Point Set Surfaces (Guillemot, Almansa, Boubekeur 2012) on point clouds\n"
"\n"
"Usage: nlpss COMMAND [OPTIONS] IN [OUT]\n"
"\n"
"Commands:\n"
"  smooth IN OUT        filtering: every sample projected onto the NLPSS\n"
"  reconstruct IN MESH  mesh of the zero set (.off, .ply or .obj by extension)\n"
"  enhance IN OUT       detail enhancement (--beta B)\n"
"  outliers IN OUT      outlier scores as a PLY property, or outliers removed (--remove)\n"
"  info IN              samples, normals, bbox, spacing, noise and default parameters\n"
"\n"
"Run `nlpss COMMAND --help` for the options of a command.\n"
"\n"
"Input: PLY (ascii or binary), XYZ, PWN, OFF; normals are estimated (jet) and oriented (MST)\n"
"when missing; given normals that are not consistently oriented are an error (exit 1) unless\n"
"--reorient re-orients them (MST). Output: PLY (binary unless --ascii) with normals and the input's other\n"
"per-point properties, samples in the input's order.\n"
"\n"
"Exit codes: 0 success; 1 data or run-time error (unreadable, malformed or empty input, no\n"
"surface, inconsistently oriented normals, normal orientation failed, unwritable output); 2 usage error (unknown command or\n"
"option, invalid value, OUT exists without --force); 130 interrupted (Ctrl-C).\n"
"\n"
"Progress: one bar per command with an ETA (a line every 5 s when stderr is not a terminal);\n"
"NLPSS_PROGRESS_LOG=FILE appends every report to FILE (label, seconds, fraction).\n";
}

inline const char* common_options_help()
{
  return
"Common options:\n"
"  --operator M         local model: apss (default), spss, imls, rimls, hpss\n"
"  --local              the local model alone (for comparison), at scale t0 if --t0 is\n"
"                       given, else at the scale chosen by cross-validation (see nlpss\n"
"                       info --local); t1 and the non-local options are then ignored\n"
"  --t0 L               coarse scale (default 22x); the patch size follows it\n"
"  --t1 L               fine scale (default: 5 times the estimated noise, at least 3x and\n"
"                       at most t0/2; see nlpss info); t1 < t0\n"
"  --patch-size L       patch side l (default t0/3)\n"
"  --patch-resolution N patches of (2N+1)^2 samples (default 2, in [1, 16])\n"
"  --h L                similarity h of eq. (9) (default: from the estimated noise)\n"
"  --alpha A            weight of the fallback, the local model where no similar patch is\n"
"                       found (default 1; 0: the non-local mean alone)\n"
"  --fallback-scale L   scale of the fallback (default: cross-validated, see 'nlpss info')\n"
"  --passes N           construction passes, in [1, 8]: each after the first over the\n"
"                       previous pass's result normals (default 1; 2 gains on dense\n"
"                       noisy scans, at twice the time: see the user manual)\n"
"  --sum S              how the non-local sums run: clustered (default: a bounded cost\n"
"                       per sample), indexed or exact (over all samples: O(N^2))\n"
"  --exact              the same as --sum exact\n"
"  --reorient           re-orient the input's normals (mst_orient_normals, 18 neighbours)\n"
"                       instead of stopping when they are not consistently oriented\n"
"  --threads N          number of threads (default: all cores)\n"
"  --seed S             seed of every random choice (mesher seeds, sampling; default 0)\n"
"  --force              overwrite an existing OUT\n"
"  --quiet              no progress and no messages (errors are still printed)\n"
"  --ascii              ASCII PLY output (default binary)\n"
"  --scalars            add per-sample properties: m (displacement), m_nl, confidence (the\n"
"                       non-local share lambda), outlier_score\n"
"  --similarity-to I    add the property similarity: non-local weight of every sample for sample I\n"
"  --render PNG         render the output to PNG with f3d (headless under xvfb-run): a mesh,\n"
"                       or the mesh of a 3x APSS over the output samples\n"
"  -h, --help           this help\n"
"A length L is absolute (0.02) or a multiple of the average spacing s with the suffix x (15x).\n";
}

inline std::string command_help(const std::string& c)
{
  std::string u;
  if (c == "smooth") u = "Usage: nlpss smooth IN OUT [OPTIONS]\nProjects every sample onto the NLPSS (paper section IV.D), or onto the local model with --local.\n";
  else if (c == "reconstruct") u = "Usage: nlpss reconstruct IN MESH [OPTIONS]\nMeshes the zero set of the NLPSS (or of the local model with --local); MESH is .off, .ply or .obj.\n"
                                   "  --mesher M           mesh_3 (default; parallel with TBB), surface_mesher, or poisson: filter\n"
                                   "                       (as smooth: positions and normals), then CGAL's Poisson reconstruction\n"
                                   "  --evaluation E       f_NL off the samples: interpolated (default; from the samples' m_NL,\n"
                                   "                       about 15x faster meshing) or exact (eq. 11 at every mesher call)\n";
  else if (c == "enhance") u = "Usage: nlpss enhance IN OUT --beta B [OPTIONS]\nDetail enhancement (eq. 12): p = Pi^t0(p) + B m_NL(p) n; B > 1 enhances, B = 1 is smoothing.\n"
                               "  --beta B             enhancement factor (required)\n";
  else if (c == "outliers") u = "Usage: nlpss outliers IN OUT [--fmax L | --percent P] [--remove] [OPTIONS]\n"
                                "Outlier scores |f_NL(p_i)| (eq. 13), written as the PLY property outlier_score, or with\n"
                                "--remove the outliers removed (kept samples in their order).\n"
                                "  --fmax L             remove samples whose score exceeds L\n"
                                "  --percent P          remove at most P percent of the samples (default 10 with --remove)\n"
                                "  --remove             remove the outliers instead of writing scores\n";
  else if (c == "info") u = "Usage: nlpss info IN [OPTIONS]\nNumber of samples, normals, bbox, average spacing s, noise estimate and the parameters\nthe defaults would choose.\n";
  return u + "\n" + common_options_help();
}

inline bool is_command(const std::string& c)
{
  return c == "smooth" || c == "reconstruct" || c == "enhance" || c == "outliers" || c == "info";
}

inline double parse_number(const std::string& opt, const std::string& v)
{
  errno = 0;
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (v.empty() || end != v.c_str() + v.size() || errno == ERANGE || !std::isfinite(x))
    throw Usage_error(opt + ": '" + v + "' is not a finite number");
  return x;
}

inline long long parse_integer(const std::string& opt, const std::string& v)
{
  errno = 0;
  char* end = nullptr;
  const long long x = std::strtoll(v.c_str(), &end, 10);
  if (v.empty() || end != v.c_str() + v.size() || errno == ERANGE)
    throw Usage_error(opt + ": '" + v + "' is not an integer");
  return x;
}

/// "0.02" (absolute) or "15x" (15 average spacings); must be finite and positive.
inline CGAL::NLPSS::Length parse_length(const std::string& opt, const std::string& v)
{
  const bool rel = !v.empty() && (v.back() == 'x' || v.back() == 'X');
  const double x = parse_number(opt, rel ? v.substr(0, v.size() - 1) : v);
  if (!(x > 0)) throw Usage_error(opt + " must be positive (got " + v + ")");
  return rel ? CGAL::NLPSS::Length::spacings(x) : CGAL::NLPSS::Length::absolute(x);
}

inline Options parse(int argc, char** argv)
{
  Options o;
  std::vector<std::string> args(argv + 1, argv + argc);
  std::vector<std::string> positional;
  std::size_t i = 0;
  if (!args.empty() && args[0] != "-h" && args[0] != "--help") {
    o.command = args[0];
    if (!is_command(o.command)) throw Usage_error("unknown command '" + o.command + "' (smooth, reconstruct, enhance, outliers, info)");
    i = 1;
  }
  for (; i < args.size(); ++i) {
    std::string a = args[i], value;
    bool has_inline = false;
    if (a.size() > 2 && a.compare(0, 2, "--") == 0) {
      const auto eq = a.find('=');
      if (eq != std::string::npos) { value = a.substr(eq + 1); a = a.substr(0, eq); has_inline = true; }
    }
    auto next = [&]() -> std::string {
      if (has_inline) return value;
      if (i + 1 >= args.size()) throw Usage_error(a + " needs a value");
      return args[++i];
    };
    auto flag = [&]() { if (has_inline) throw Usage_error(a + " takes no value"); return true; };
    if (a == "-h" || a == "--help") o.help = flag();
    else if (a == "--operator") {
      o.op = next();
      if (o.op != "apss" && o.op != "spss" && o.op != "imls" && o.op != "rimls" && o.op != "hpss")
        throw Usage_error("unknown operator '" + o.op + "' (apss, spss, imls, rimls, hpss)");
    }
    else if (a == "--local") o.local = flag();
    else if (a == "--t0") o.t0 = parse_length(a, next());
    else if (a == "--t1") o.t1 = parse_length(a, next());
    else if (a == "--patch-size") o.patch_size = parse_length(a, next());
    else if (a == "--fallback-scale") o.fallback_scale = parse_length(a, next());
    else if (a == "--h") o.h = parse_length(a, next());
    else if (a == "--patch-resolution") {
      const long long n = parse_integer(a, next());
      if (n < 1 || n > 16) throw Usage_error("--patch-resolution must be in [1, 16] (got " + std::to_string(n) + ")");
      o.patch_resolution = int(n);
    }
    else if (a == "--alpha") {
      const double x = parse_number(a, next());
      if (x < 0) throw Usage_error("--alpha must be non-negative");
      o.alpha = x;
    }
    else if (a == "--passes") {
      const long long n = parse_integer(a, next());
      if (n < 1 || n > 8) throw Usage_error("--passes must be in [1, 8] (got " + std::to_string(n) + ")");
      o.passes = int(n);
    }
    else if (a == "--exact") o.exact = flag();
    else if (a == "--sum") {
      o.sum = next();
      if (o.sum != "clustered" && o.sum != "indexed" && o.sum != "exact")
        throw Usage_error("unknown sum '" + o.sum + "' (clustered, indexed, exact)");
    }
    else if (a == "--reorient") o.reorient = flag();
    else if (a == "--threads") {
      const long long n = parse_integer(a, next());
      if (n < 1 || n > 4096) throw Usage_error("--threads must be in [1, 4096]");
      o.threads = int(n);
    }
    else if (a == "--seed") {
      const long long s = parse_integer(a, next());
      if (s < 0) throw Usage_error("--seed must be non-negative");
      o.seed = std::uint64_t(s);
    }
    else if (a == "--force") o.force = flag();
    else if (a == "--quiet") o.quiet = flag();
    else if (a == "--ascii") o.ascii = flag();
    else if (a == "--scalars") o.scalars = flag();
    else if (a == "--similarity-to") {
      const long long s = parse_integer(a, next());
      if (s < 0) throw Usage_error("--similarity-to must be a sample index >= 0");
      o.similarity_to = s;
    }
    else if (a == "--render") { o.render = next(); if (o.render.empty()) throw Usage_error("--render needs a file name"); }
    else if (a == "--beta" && o.command == "enhance") o.beta = parse_number(a, next());
    else if (a == "--fmax" && o.command == "outliers") {
      o.fmax = parse_length(a, next());
    }
    else if (a == "--percent" && o.command == "outliers") {
      const double p = parse_number(a, next());
      if (!(p >= 0 && p <= 100)) throw Usage_error("--percent must be in [0, 100]");
      o.percent = p;
    }
    else if (a == "--remove" && o.command == "outliers") o.remove = flag();
    else if (a == "--mesher" && o.command == "reconstruct") {
      o.mesher = next();
      if (o.mesher != "mesh_3" && o.mesher != "surface_mesher" && o.mesher != "poisson")
        throw Usage_error("unknown mesher '" + o.mesher + "' (mesh_3, surface_mesher, poisson)");
    }
    else if (a == "--evaluation" && o.command == "reconstruct") {
      o.evaluation = next();
      if (o.evaluation != "interpolated" && o.evaluation != "exact")
        throw Usage_error("unknown evaluation '" + o.evaluation + "' (interpolated, exact)");
    }
    else if (a.size() > 1 && a[0] == '-') throw Usage_error("unknown option '" + a + "'" + (o.command.empty() ? "" : " for " + o.command));
    else positional.push_back(a);
  }
  if (o.help) return o;
  if (o.command.empty()) throw Usage_error("no command given (smooth, reconstruct, enhance, outliers, info); see nlpss --help");
  const std::size_t want = o.command == "info" ? 1 : 2;
  if (positional.size() != want)
    throw Usage_error(o.command + " takes " + (want == 1 ? std::string("one file, IN") : std::string("two files, IN and OUT")) +
                      " (got " + std::to_string(positional.size()) + "); see nlpss " + o.command + " --help");
  o.in = positional[0];
  if (want == 2) o.out = positional[1];
  if (o.command == "enhance" && !o.beta) throw Usage_error("enhance needs --beta B");
  if (!o.local && o.t0 && o.t1 && o.t0->in_spacing_units == o.t1->in_spacing_units && !(o.t1->value < o.t0->value))
  {
    auto str = [](const CGAL::NLPSS::Length& l) {
      char b[64];
      std::snprintf(b, sizeof b, "%g%s", l.value, l.in_spacing_units ? "x" : "");
      return std::string(b);
    };
    throw Usage_error("t1 must be smaller than t0 (t1 = " + str(*o.t1) + ", t0 = " + str(*o.t0) + ")");
  }
  if (o.command == "info" && !o.render.empty()) throw Usage_error("info writes no file to render");
  return o;
}

/// The library's parameters with the command line's overrides (t1 automatic unless given; the
/// patch size follows t0 by default); `reconstruct` starts from `Parameters::for_meshing()`,
/// but with `--mesher poisson`, which filters the samples, from the filtering defaults.
inline CGAL::NLPSS::Parameters make_parameters(const Options& o)
{
  const bool meshes_f = o.command == "reconstruct" && o.mesher != "poisson";
  CGAL::NLPSS::Parameters p = meshes_f ? CGAL::NLPSS::Parameters::for_meshing() : CGAL::NLPSS::Parameters();
  if (o.t0) p.t0 = *o.t0;
  if (o.t1) p.t1 = *o.t1;
  if (o.patch_size) p.patch_size = *o.patch_size;
  if (o.patch_resolution) p.patch_resolution = *o.patch_resolution;
  if (o.alpha) p.alpha = *o.alpha;
  if (o.fallback_scale) p.fallback_scale = *o.fallback_scale;
  if (o.passes) p.passes = *o.passes;
  p.exact_sum = o.exact;
  p.sum = o.sum == "exact" ? CGAL::NLPSS::Sum::exact : o.sum == "indexed" ? CGAL::NLPSS::Sum::indexed : CGAL::NLPSS::Sum::clustered;
  if (meshes_f)
    p.evaluation = o.evaluation == "exact" ? CGAL::NLPSS::Evaluation::exact : CGAL::NLPSS::Evaluation::interpolated;
  return p;  // h needs the spacing: see resolve_h()
}

} // namespace nlpss_cli

#endif
