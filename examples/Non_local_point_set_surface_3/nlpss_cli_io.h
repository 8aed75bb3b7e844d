// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Input, output, progress and interruption of the `nlpss` driver.
#ifndef NLPSS_CLI_IO_H
#define NLPSS_CLI_IO_H

#include "nlpss_cli_options.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/NLPSS/IO/PLY_header.h>
#include <CGAL/Point_set_3.h>
#include <CGAL/Point_set_3/IO.h>
#include <CGAL/PSS_sample_set_3.h>
#include <CGAL/jet_estimate_normals.h>
#include <CGAL/mst_orient_normals.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <time.h>
#include <unistd.h>

namespace nlpss_cli {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Vector = K::Vector_3;
using Point_set = CGAL::Point_set_3<Point, Vector>;
namespace fs = std::filesystem;

// ---- messages --------------------------------------------------------------------------
inline bool& quiet_flag() { static bool q = false; return q; }
inline void say(const std::string& s) { if (!quiet_flag()) std::cerr << "nlpss: " << s << std::endl; }

// ---- interruption ----------------------------------------------------------------------
inline volatile std::sig_atomic_t g_interrupted = 0;
inline std::int64_t g_interrupted_at_ns = 0;  // written by the handler only
inline std::int64_t monotonic_ns()            // clock_gettime is async-signal-safe
{
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return std::int64_t(t.tv_sec) * 1000000000 + t.tv_nsec;
}
extern "C" inline void nlpss_on_sigint(int)
{
  const std::int64_t now = monotonic_ns();
  if (!g_interrupted) {
    g_interrupted_at_ns = now;
    g_interrupted = 1;
    return;
  }
  // A second Ctrl-C leaves at once, without the clean-up. One sent within half a second of the
  // first is the same interruption delivered twice: `timeout -s INT` signals the process and
  // then its process group, and both can arrive separately.
  if (now - g_interrupted_at_ns > 500000000) std::_Exit(EXIT_INTERRUPTED);
}
inline void install_sigint_handler()
{
  struct sigaction sa {};
  sa.sa_handler = nlpss_on_sigint;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
}
inline void check_interrupted() { if (g_interrupted) throw Interrupted(); }

// ---- progress ---------------------------------------------------------------------------
/// The library callback: draws a bar with percentage and ETA on a terminal, a plain line
/// every few seconds otherwise; returns false (cancel) after SIGINT.
class Progress
{
public:
  explicit Progress(std::string label)
    : m_label(std::move(label)), m_tty(isatty(2) != 0), m_start(Clock::now()), m_last(m_start) {}
  ~Progress() { finish(); }

  bool operator()(double f)
  {
    if (g_interrupted) return false;
    f = std::clamp(f, 0.0, 1.0);
    const auto now = Clock::now();
    if (trace()) *trace() << m_label << '\t' << std::chrono::duration<double>(now - m_start).count() << '\t' << f << '\n';
    if (quiet_flag()) return true;
    const double since = std::chrono::duration<double>(now - m_last).count();
    if (since < (m_tty ? 0.1 : 5.0) && f < 1) return true;
    // A plain line every few seconds; the final one only after an earlier one.
    if (!m_tty && f >= 1 && (m_printed_final || !m_printed_any)) return true;
    m_last = now;
    const double elapsed = std::chrono::duration<double>(now - m_start).count();
    const std::string eta = f > 0.01 ? duration(elapsed * (1 - f) / f) : std::string("--:--");
    if (m_tty) {
      const int width = 30, full = int(f * width + 0.5);
      std::cerr << "\r" << m_label << " [" << std::string(full, '#') << std::string(width - full, '.') << "] "
                << int(f * 100) << "% ETA " << eta << "   " << std::flush;
      m_drawn = true;
    } else {
      std::cerr << "nlpss: " << m_label << " " << int(f * 100) << "% (elapsed " << duration(elapsed) << ", ETA " << eta << ")" << std::endl;
      m_printed_any = true;
      if (f >= 1) m_printed_final = true;
    }
    return true;
  }
  std::function<bool(double)> callback() { return [this](double f) { return (*this)(f); }; }
  void finish()
  {
    if (m_drawn) { std::cerr << "\r" << std::string(m_label.size() + 50, ' ') << "\r" << std::flush; m_drawn = false; }
  }
  double seconds() const { return std::chrono::duration<double>(Clock::now() - m_start).count(); }

private:
  using Clock = std::chrono::steady_clock;
  // NLPSS_PROGRESS_LOG=FILE appends every call (label, seconds, fraction): how the bar's ETA
  // is checked against the real run (doc/benchmarks.md).
  static std::ofstream* trace()
  {
    static std::unique_ptr<std::ofstream> file = [] {
      const char* path = std::getenv("NLPSS_PROGRESS_LOG");
      return path && *path ? std::make_unique<std::ofstream>(path, std::ios::app) : nullptr;
    }();
    return file.get();
  }
  static std::string duration(double s)
  {
    const long t = long(s + 0.5);
    char b[32];
    std::snprintf(b, sizeof b, "%ld:%02ld", t / 60, t % 60);
    return b;
  }
  std::string m_label;
  bool m_tty, m_drawn = false, m_printed_any = false, m_printed_final = false;
  Clock::time_point m_start, m_last;
};

// ---- input ----------------------------------------------------------------------------
inline std::string lower_extension(const std::string& path)
{
  std::string e = fs::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return e;
}

/// Reads IN into `ps` (all its properties), checks it, estimates and orients normals if
/// missing. Throws Runtime_error with a one-line message.
inline void read_input(const std::string& path, Point_set& ps, bool& had_normals)
{
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Runtime_error("cannot read '" + path + "': no such file");
  if (fs::is_directory(path, ec)) throw Runtime_error("cannot read '" + path + "': is a directory");
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw Runtime_error("cannot read '" + path + "': permission denied or unreadable");
    if (probe.peek() == std::ifstream::traits_type::eof()) throw Runtime_error("'" + path + "' is empty");
  }
  const std::string ext = lower_extension(path);
  if (ext != ".ply" && ext != ".xyz" && ext != ".pwn" && ext != ".off")
    throw Runtime_error("'" + path + "': unknown format '" + ext + "' (PLY, XYZ, PWN or OFF)");
  if (ext == ".ply") {  // CGAL 5.5's PLY reader has undefined behaviour on some bad headers
    std::ifstream is(path, std::ios::binary);
    std::string why;
    if (!CGAL::NLPSS::IO::check_PLY_header(is, &why))
      throw Runtime_error("'" + path + "': malformed ply file (" + why + ")");
  }
  bool ok = false;
  try {
    // CGAL's readers print diagnostics on std::cerr; keep them out of our one-line messages.
    std::stringstream sink;
    auto* old = std::cerr.rdbuf(sink.rdbuf());
    try { ok = CGAL::IO::read_point_set(path, ps); } catch (...) { std::cerr.rdbuf(old); throw; }
    std::cerr.rdbuf(old);
  } catch (const std::exception& e) {
    throw Runtime_error("'" + path + "': malformed " + ext.substr(1) + " file (" + e.what() + ")");
  }
  if (!ok) throw Runtime_error("'" + path + "': malformed or truncated " + ext.substr(1) + " file");
  if (ps.size() == 0) throw Runtime_error("'" + path + "' contains no points");
  for (Point_set::Index i : ps) {
    const Point& p = ps.point(i);
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()))
      throw Runtime_error("'" + path + "': sample " + std::to_string(std::size_t(i)) + " has a NaN or infinite coordinate");
  }
  if (ps.size() < CGAL::PSS_sample_set_3::minimum_number_of_samples)
    throw Runtime_error("'" + path + "': " + std::to_string(ps.size()) + " samples, at least " +
                        std::to_string(CGAL::PSS_sample_set_3::minimum_number_of_samples) + " are needed to define a surface");
  had_normals = ps.has_normal_map();
  if (had_normals) {
    for (Point_set::Index i : ps) {
      const Vector& n = ps.normal(i);
      if (!std::isfinite(n.x()) || !std::isfinite(n.y()) || !std::isfinite(n.z()))
        throw Runtime_error("'" + path + "': sample " + std::to_string(std::size_t(i)) + " has a NaN or infinite normal");
    }
    return;
  }
  // Validate the positions (one point, one line) before estimating anything.
  {
    std::vector<CGAL::NLPSS::Vector3> p, n(ps.size(), CGAL::NLPSS::Vector3::UnitZ());
    for (Point_set::Index i : ps) p.emplace_back(ps.point(i).x(), ps.point(i).y(), ps.point(i).z());
    try { CGAL::PSS_sample_set_3 check(std::move(p), std::move(n)); }
    catch (const CGAL::NLPSS::Invalid_point_set& e) { throw Runtime_error("'" + path + "': " + e.what()); }
  }
  say("'" + path + "' has no normals: estimating them (jet_estimate_normals, 18 neighbours) and orienting them (mst_orient_normals)");
  // Work on a copy carrying the original index: mst_orient_normals reorders its range.
  using Item = std::tuple<Point, Vector, std::size_t>;
  std::vector<Item> items;
  items.reserve(ps.size());
  for (Point_set::Index i : ps) items.emplace_back(ps.point(i), Vector(0, 0, 0), std::size_t(i));
  const auto np = CGAL::parameters::point_map(CGAL::Nth_of_tuple_property_map<0, Item>())
                      .normal_map(CGAL::Nth_of_tuple_property_map<1, Item>());
  const unsigned k = unsigned((std::min<std::size_t>)(18, ps.size() - 1));
  CGAL::jet_estimate_normals<CGAL::Parallel_if_available_tag>(items, k, np);
  check_interrupted();
  const auto unoriented = CGAL::mst_orient_normals(items, k, np);
  check_interrupted();
  const std::size_t bad = std::size_t(std::distance(unoriented, items.end()));
  if (bad > 0)
    throw Runtime_error("'" + path + "': normal orientation failed for " + std::to_string(bad) + " of " +
                        std::to_string(items.size()) + " samples (disconnected or too sparse data); give oriented normals");
  ps.add_normal_map();
  for (const Item& it : items) ps.normal(Point_set::Index(std::uint32_t(std::get<2>(it)))) = std::get<1>(it);
}

// ---- output ---------------------------------------------------------------------------
/// Checks OUT before any work: not the input, not existing unless --force, directory writable.
inline void check_output(const Options& o, const std::string& out)
{
  std::error_code ec;
  if (fs::exists(out, ec)) {
    if (fs::equivalent(o.in, out, ec)) throw Usage_error("OUT '" + out + "' is the input file, which is never modified");
    if (!o.force) throw Usage_error("'" + out + "' exists (use --force to overwrite it)");
    if (fs::is_directory(out, ec)) throw Runtime_error("cannot write '" + out + "': is a directory");
  }
  fs::path dir = fs::path(out).parent_path();
  if (dir.empty()) dir = ".";
  if (!fs::is_directory(dir, ec)) throw Runtime_error("cannot write '" + out + "': no directory '" + dir.string() + "'");
  if (access(dir.c_str(), W_OK) != 0) throw Runtime_error("cannot write '" + out + "': directory '" + dir.string() + "' is not writable");
}

/// Writes through a temporary file in OUT's directory, renamed onto OUT when complete, so
/// that a failure or Ctrl-C never leaves a half-written OUT. `write(tmp)` returns success.
inline void atomic_write(const std::string& out, const std::function<bool(const std::string&)>& write)
{
  const fs::path target(out);
  fs::path tmp = target.parent_path() /
                 ("." + target.stem().string() + ".nlpss-tmp-" + std::to_string(getpid()) + target.extension().string());
  bool ok = false;
  try { ok = write(tmp.string()); } catch (...) { ok = false; }
  std::error_code ec;
  if (!ok) { fs::remove(tmp, ec); throw Runtime_error("cannot write '" + out + "'"); }
  if (g_interrupted) { fs::remove(tmp, ec); throw Interrupted(); }
  fs::rename(tmp, target, ec);
  if (ec) { fs::remove(tmp, ec); throw Runtime_error("cannot write '" + out + "': " + ec.message()); }
}

inline void write_point_set(const std::string& out, const Point_set& ps, bool ascii)
{
  atomic_write(out, [&](const std::string& tmp) {
    std::ofstream os(tmp, std::ios::binary);
    if (!os) return false;
    if (ascii) os.precision(17);
    CGAL::IO::set_mode(os, ascii ? CGAL::IO::ASCII : CGAL::IO::BINARY);
    if (!CGAL::IO::write_PLY(os, ps, "written by nlpss")) return false;
    os.close();
    return bool(os);
  });
}

// ---- rendering --------------------------------------------------------------------------
/// Renders the mesh `file` to `png` with f3d, under xvfb-run when there is no display.
inline void render(const std::string& file, const std::string& png)
{
  auto quote = [](const std::string& s) {
    std::string r = "'";
    for (char c : s) { if (c == '\'') r += "'\\''"; else r += c; }
    return r + "'";
  };
  const bool display = std::getenv("DISPLAY") && *std::getenv("DISPLAY");
  std::string cmd = display ? "" : "xvfb-run -a -s '-screen 0 1280x1024x24' ";
  cmd += "f3d --quiet --resolution=1000,1000 --up=+Z --camera-azimuth-angle=30 --camera-elevation-angle=25 -a ";
  cmd += "--output=" + quote(png) + " " + quote(file) + " >/dev/null 2>&1";
  if (std::system(("command -v f3d >/dev/null 2>&1" + std::string(display ? "" : " && command -v xvfb-run >/dev/null 2>&1")).c_str()) != 0)
    throw Runtime_error("--render needs f3d" + std::string(display ? "" : " and xvfb-run") + " (apt-get install f3d xvfb xauth)");
  if (std::system(cmd.c_str()) != 0 || !fs::exists(png)) throw Runtime_error("rendering '" + png + "' with f3d failed");
  say("rendered " + png);
}

} // namespace nlpss_cli

#endif
