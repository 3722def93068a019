// DBSCAN (Ester et al. 1996) over 2-D points, with a uniform-grid spatial index.
#pragma once
#include <vector>
#include <opencv2/core.hpp>

namespace refdet {

enum class Metric { L2, L1 };

struct DbscanOptions {
    double eps = 0.2;       // neighbourhood radius, in the points' units
    int min_points = 10;    // core point: at least this many neighbours, itself included
    Metric metric = Metric::L2;
    bool use_grid = true;   // false: brute-force neighbour search (the reference path)
};

constexpr int kNoise = -1;

// The library's per-frame epsilon: eps_eff = (d_max - d_min) * eps + d_min, where d_min and
// d_max are the smallest and largest distance between two different points (i < j) under
// `metric`. Fewer than 2 points: eps unchanged.
double rescaled_eps(const std::vector<cv::Point2d>& points, double eps, Metric metric);

// Cluster label per point: kNoise or 0..k-1. Clusters are numbered by their lowest-index
// core point and grown one at a time, so a border point joins the lowest-numbered cluster
// whose core reaches it: the labels depend on the points' order, never on the order a
// neighbour query returns them in (grid and brute force give identical labels).
std::vector<int> dbscan(const std::vector<cv::Point2d>& points, const DbscanOptions& options);

}  // namespace refdet
