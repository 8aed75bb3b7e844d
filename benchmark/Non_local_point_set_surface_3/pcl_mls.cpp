// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#include "pcl_mls.h"

#include <algorithm>
#include <stdexcept>
#include <thread>

#ifdef NLPSS_WITH_PCL
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/surface/mls.h>
#endif

namespace nlpss_bench {

#ifdef NLPSS_WITH_PCL
bool pcl_available() { return true; }

std::vector<std::array<double, 6>> pcl_mls_smooth(const std::vector<std::array<double, 3>>& points, double radius,
                                                  int order, int threads)
{
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  cloud->reserve(points.size());
  for (const auto& p : points) cloud->push_back(pcl::PointXYZ(float(p[0]), float(p[1]), float(p[2])));
  pcl::MovingLeastSquares<pcl::PointXYZ, pcl::PointNormal> mls;
  mls.setInputCloud(cloud);
  mls.setSearchMethod(pcl::search::KdTree<pcl::PointXYZ>::Ptr(new pcl::search::KdTree<pcl::PointXYZ>));
  mls.setSearchRadius(radius);
  mls.setPolynomialOrder(order);
  mls.setComputeNormals(true);
  mls.setNumberOfThreads(unsigned(threads > 0 ? threads : int((std::max)(1u, std::thread::hardware_concurrency()))));
  pcl::PointCloud<pcl::PointNormal> out;
  mls.process(out);
  std::vector<std::array<double, 6>> r;
  r.reserve(out.size());
  for (const auto& q : out) r.push_back({q.x, q.y, q.z, q.normal_x, q.normal_y, q.normal_z});
  return r;
}
#else
bool pcl_available() { return false; }

std::vector<std::array<double, 6>> pcl_mls_smooth(const std::vector<std::array<double, 3>>&, double, int, int)
{
  throw std::runtime_error("nlpss_accuracy was built without PCL");
}
#endif

} // namespace nlpss_bench
