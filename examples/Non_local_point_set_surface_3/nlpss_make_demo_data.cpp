// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Built-in data for the demo and the driver's tests, from the procedural ground-truth shapes
// of test/Non_local_point_set_surface_3/include/nlpss_test_shapes.h (no download):
//
//   nlpss_make_demo_data sample OUT.{ply,xyz,pwn,off} [--shape S] [--n N] [--sigma P] [--seed S] [--no-normals] [--ascii]
//       N samples (default 20000) of shape S (default bumpy_sphere: 120 identical bumps),
//       Gaussian noise of P percent of the bbox diagonal (default 0.5), jet normals oriented by
//       the truth (or none), written as PLY with a per-sample property `label` (int).
//   nlpss_make_demo_data truth OUT.off [--shape S]
//       the true surface (a dense triangle mesh).
//   nlpss_make_demo_data distance FILE... [--shape S] [--seed S]
//       RMS, 95th percentile and max distance to the true surface of each file's samples (a
//       point set) or of 50000 points sampled on its faces (a mesh), in absolute units and in
//       percent of the bbox diagonal, one line per file.
//   nlpss_make_demo_data bad DIR
//       the malformed inputs of the driver's tests (see test_cli.cmake).
//   nlpss_make_demo_data crop IN.ply OUT.ply --box X0,Y0,Z0,X1,Y1,Z1
//       the samples of IN inside the box, with all their properties (close-up renderings).
//   nlpss_make_demo_data scans DIR OUT.ply
//       the Stanford bunny's raw range scans of DIR (its bun.conf) registered into one point
//       set with jet normals (see bunny_range_scans), e.g. DIR = ../shared/data/stanford_bunny/scans.
#include "nlpss_test_shapes.h"

#include <CGAL/Point_set_3.h>
#include <CGAL/Point_set_3/IO.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>
#include <CGAL/IO/polygon_soup_io.h>

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <fstream>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

using namespace nlpss_test;
using Point_set = CGAL::Point_set_3<Point, Vector>;

namespace {

int usage()
{
  std::cerr << "usage: nlpss_make_demo_data sample OUT.ply [--shape S] [--n N] [--sigma PERCENT] [--seed S] [--no-normals] [--ascii]\n"
               "       nlpss_make_demo_data truth OUT.off [--shape S]\n"
               "       nlpss_make_demo_data distance FILE... [--shape S]\n"
               "       nlpss_make_demo_data bad DIR\n"
               "       nlpss_make_demo_data crop IN.ply OUT.ply --box X0,Y0,Z0,X1,Y1,Z1\n"
               "       nlpss_make_demo_data scans DIR OUT.ply\n";
  return 2;
}

void write_text(const std::string& path, const std::string& text)
{
  std::ofstream os(path, std::ios::binary);
  os << text;
}

// Every malformed input the driver must reject cleanly.
void write_bad_inputs(const std::string& dir)
{
  auto xyz = [](const std::vector<std::array<double, 3>>& p) {
    std::string s;
    char b[128];
    for (const auto& q : p) { std::snprintf(b, sizeof b, "%.17g %.17g %.17g\n", q[0], q[1], q[2]); s += b; }
    return s;
  };
  write_text(dir + "/empty.xyz", "");
  write_text(dir + "/empty.ply", "");
  write_text(dir + "/one.xyz", xyz({{0, 0, 0}}));
  write_text(dir + "/three.xyz", xyz({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}));
  std::vector<std::array<double, 3>> nan;
  for (int i = 0; i < 50; ++i) nan.push_back({std::cos(i * 0.3), std::sin(i * 0.3), 0.01 * i});
  std::string s = xyz(nan);
  s += "nan 0 0\n";
  write_text(dir + "/nan.xyz", s);
  {  // a binary PLY with one NaN coordinate (text readers already reject "nan" as malformed)
    Point_set ps;
    for (const auto& q : nan) ps.insert(Point(q[0], q[1], q[2]));
    ps.insert(Point(std::numeric_limits<double>::quiet_NaN(), 0, 0));
    std::ofstream os(dir + "/nan.ply", std::ios::binary);
    CGAL::IO::set_mode(os, CGAL::IO::BINARY);
    CGAL::IO::write_PLY(os, ps);
  }
  std::vector<std::array<double, 3>> same(50, {1, 2, 3}), line;
  write_text(dir + "/same.xyz", xyz(same));
  for (int i = 0; i < 50; ++i) line.push_back({0.1 * i, 0.2 * i, -0.1 * i});
  write_text(dir + "/collinear.xyz", xyz(line));
  // A valid binary PLY, then truncated to a third of its vertex data.
  {
    Point_set ps;
    ps.add_normal_map();
    const Point_list pts = sample(make_shape("sphere"), 200, 0.0, 3, Normals::exact);
    for (const auto& p : pts) ps.insert(p.first, p.second);
    std::ofstream os(dir + "/good_binary.ply", std::ios::binary);
    CGAL::IO::set_mode(os, CGAL::IO::BINARY);
    CGAL::IO::write_PLY(os, ps);
  }
  {
    std::ifstream is(dir + "/good_binary.ply", std::ios::binary);
    std::string all((std::istreambuf_iterator<char>(is)), std::istreambuf_iterator<char>());
    const std::size_t header = all.find("end_header\n") + 11;
    write_text(dir + "/truncated.ply", all.substr(0, header + (all.size() - header) / 3));
  }
  // The header announces 1000 vertices, the body has 10.
  {
    std::string t = "ply\nformat ascii 1.0\nelement vertex 1000\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
    for (int i = 0; i < 10; ++i) t += std::to_string(i) + " " + std::to_string(i * i % 7) + " " + std::to_string(i % 3) + "\n";
    write_text(dir + "/lying_header.ply", t);
  }
  // Random bytes, under every extension the driver reads.
  {
    Rng rng(7);
    std::string r;
    for (int i = 0; i < 4096; ++i) r += char(rng.g() & 0xff);
    for (const char* e : {"ply", "xyz", "off", "pwn"}) write_text(dir + std::string("/random.") + e, r);
  }
  write_text(dir + "/unknown.abc", "0 0 0\n1 0 0\n");
}

struct Measured { double rms, p95, max; std::size_t n; bool mesh; };

Measured measure(const Ground_truth& gt, const std::string& file, std::uint64_t seed)
{
  std::vector<Point> pts;
  bool is_mesh = false;
  {
    std::vector<Point> vertices;
    std::vector<std::vector<std::size_t>> faces;
    const std::string ext = file.substr(file.find_last_of('.') + 1);
    std::stringstream sink;
    auto* old = std::cerr.rdbuf(sink.rdbuf());
    const bool soup = (ext == "off" || ext == "obj" || ext == "ply") && CGAL::IO::read_polygon_soup(file, vertices, faces);
    std::cerr.rdbuf(old);
    if (soup && !faces.empty()) {
      is_mesh = true;
      // Uniform samples by area on the triangles (fan triangulation of polygons).
      std::vector<std::array<Point, 3>> tri;
      std::vector<double> cum;
      double total = 0;
      for (const auto& f : faces)
        for (std::size_t k = 1; k + 1 < f.size(); ++k) {
          tri.push_back({vertices[f[0]], vertices[f[k]], vertices[f[k + 1]]});
          total += std::sqrt(CGAL::squared_area(vertices[f[0]], vertices[f[k]], vertices[f[k + 1]]));
          cum.push_back(total);
        }
      Rng rng(seed);
      for (int i = 0; i < 50000; ++i) {
        const std::size_t t = std::min<std::size_t>(std::lower_bound(cum.begin(), cum.end(), rng.uniform() * total) - cum.begin(), tri.size() - 1);
        double a = rng.uniform(), b = rng.uniform();
        if (a + b > 1) { a = 1 - a; b = 1 - b; }
        pts.push_back(tri[t][0] + a * (tri[t][1] - tri[t][0]) + b * (tri[t][2] - tri[t][0]));
      }
    }
  }
  if (!is_mesh) {
    Point_set ps;
    if (!CGAL::IO::read_point_set(file, ps) || ps.empty()) throw std::runtime_error("cannot read " + file);
    for (auto i : ps) pts.push_back(ps.point(i));
  }
  const auto e = gt.errors(pts);
  return {e.rms, e.p95, e.max, pts.size(), is_mesh};
}

} // namespace

int main(int argc, char** argv)
{
  if (argc < 3) return usage();
  const std::string cmd = argv[1];
  std::vector<std::string> files;
  std::string shape = "bumpy_sphere";
  std::size_t n = 20000;
  double sigma_percent = 0.5;
  std::uint64_t seed = 1;
  bool normals = true, ascii = false;
  std::vector<double> box;
  try {
    for (int i = 2; i < argc; ++i) {
      const std::string a = argv[i];
      auto next = [&]() { if (i + 1 >= argc) throw std::runtime_error(a + " needs a value"); return std::string(argv[++i]); };
      if (a == "--shape") shape = next();
      else if (a == "--n") n = std::stoul(next());
      else if (a == "--sigma") sigma_percent = std::stod(next());
      else if (a == "--seed") seed = std::stoull(next());
      else if (a == "--no-normals") normals = false;
      else if (a == "--ascii") ascii = true;
      else if (a == "--box") {
        std::stringstream in(next());
        std::string x;
        while (std::getline(in, x, ',')) box.push_back(std::stod(x));
        if (box.size() != 6) throw std::runtime_error("--box needs 6 numbers X0,Y0,Z0,X1,Y1,Z1");
      }
      else if (!a.empty() && a[0] == '-') throw std::runtime_error("unknown option " + a);
      else files.push_back(a);
    }
    if (files.empty()) return usage();
    if (cmd == "bad") { write_bad_inputs(files[0]); return 0; }
    if (cmd == "scans") {
      if (files.size() != 2) return usage();
      const Point_list pts = bunny_range_scans(files[0]);
      if (pts.empty()) throw std::runtime_error("cannot read the range scans of " + files[0] + "/bun.conf");
      Point_set ps;
      ps.add_normal_map();
      for (const auto& p : pts) ps.insert(p.first, p.second);
      std::ofstream os(files[1], std::ios::binary);
      CGAL::IO::set_mode(os, CGAL::IO::BINARY);
      if (!CGAL::IO::write_PLY(os, ps)) return 1;
      std::cerr << "nlpss_make_demo_data: " << ps.size() << " samples of the merged range scans -> " << files[1] << "\n";
      return 0;
    }
    if (cmd == "crop") {
      if (files.size() != 2 || box.empty()) return usage();
      Point_set ps;
      if (!CGAL::IO::read_point_set(files[0], ps)) throw std::runtime_error("cannot read " + files[0]);
      auto outside = [&](Point_set::Index i) {
        const Point& p = ps.point(i);
        return !(p.x() >= box[0] && p.y() >= box[1] && p.z() >= box[2] && p.x() <= box[3] && p.y() <= box[4] && p.z() <= box[5]);
      };
      ps.remove(std::partition(ps.begin(), ps.end(), [&](Point_set::Index i) { return !outside(i); }), ps.end());
      ps.collect_garbage();
      std::ofstream os(files[1], std::ios::binary);
      CGAL::IO::set_mode(os, CGAL::IO::BINARY);
      if (!CGAL::IO::write_PLY(os, ps)) return 1;
      std::cerr << "nlpss_make_demo_data: " << ps.size() << " samples in the box -> " << files[1] << "\n";
      return 0;
    }
    const Mesh mesh = make_shape(shape);
    const double diag = bbox_diagonal(mesh);
    if (cmd == "truth") {
      Point_set dummy;
      std::ofstream os(files[0]);
      os.precision(17);
      os << "OFF\n" << mesh.vertices.size() << " " << mesh.faces.size() << " 0\n";
      for (const auto& p : mesh.vertices) os << p << "\n";
      for (const auto& f : mesh.faces) os << "3 " << f[0] << " " << f[1] << " " << f[2] << "\n";
      return os ? 0 : 1;
    }
    if (cmd == "sample") {
      const Point_list pts = sample(mesh, n, sigma_percent / 100 * diag, seed, Normals::estimated);
      Point_set ps;
      if (normals) ps.add_normal_map();
      auto label = ps.add_property_map<int>("label", 0).first;
      for (std::size_t i = 0; i < pts.size(); ++i) {
        auto it = normals ? ps.insert(pts[i].first, pts[i].second) : ps.insert(pts[i].first);
        label[*it] = int(i % 7);
      }
      const std::string ext = files[0].substr(files[0].find_last_of('.') + 1);
      std::ofstream os(files[0], std::ios::binary);
      os.precision(17);
      CGAL::IO::set_mode(os, ascii || ext != "ply" ? CGAL::IO::ASCII : CGAL::IO::BINARY);
      bool ok = true;
      if (ext == "ply") ok = CGAL::IO::write_PLY(os, ps);
      else {  // plain text: OFF (points only), XYZ and PWN (with normals unless --no-normals)
        if (ext == "off") os << "OFF\n" << pts.size() << " 0 0\n";
        for (const auto& p : pts) {
          os << p.first;
          if (normals && ext != "off") os << " " << p.second;
          os << "\n";
        }
        ok = bool(os);
      }
      if (!ok) return 1;
      std::cerr << "nlpss_make_demo_data: " << n << " samples of " << shape << ", sigma " << sigma_percent
                << "% of the diagonal (" << sigma_percent / 100 * diag << "), seed " << seed << " -> " << files[0] << "\n";
      return 0;
    }
    if (cmd == "distance") {
      const Ground_truth gt(mesh);
      for (const auto& f : files) {
        const Measured m = measure(gt, f, seed);
        std::printf("%s %s n=%zu rms=%.6g p95=%.6g max=%.6g rms%%=%.4f p95%%=%.4f diag=%.6g\n", f.c_str(),
                    m.mesh ? "mesh" : "points", m.n, m.rms, m.p95, m.max, 100 * m.rms / diag, 100 * m.p95 / diag, diag);
      }
      return 0;
    }
    return usage();
  } catch (const std::exception& e) {
    std::cerr << "nlpss_make_demo_data: " << e.what() << "\n";
    return 1;
  }
}
