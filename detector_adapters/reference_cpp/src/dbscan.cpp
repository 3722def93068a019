#include "dbscan.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace refdet {
namespace {

bool within(const cv::Point2d& a, const cv::Point2d& b, double eps, Metric metric) {
    const double dx = a.x - b.x, dy = a.y - b.y;
    if (metric == Metric::L1) return std::abs(dx) + std::abs(dy) <= eps;
    return dx * dx + dy * dy <= eps * eps;
}

double distance(const cv::Point2d& a, const cv::Point2d& b, Metric metric) {
    const double dx = a.x - b.x, dy = a.y - b.y;
    return metric == Metric::L1 ? std::abs(dx) + std::abs(dy) : std::sqrt(dx * dx + dy * dy);
}

// Neighbour queries: all points within eps of point i (itself included), in no set order.
class NeighbourIndex {
public:
    // Cells are at least eps wide (and never 0 wide, for eps = 0 from identical points).
    NeighbourIndex(const std::vector<cv::Point2d>& pts, const DbscanOptions& opt)
        : pts_(pts), opt_(opt), cell_(std::max(opt.eps, 1e-12)) {
        if (!opt.use_grid || pts.empty()) return;
        min_x_ = min_y_ = 1e300;
        for (const auto& p : pts) {
            min_x_ = std::min(min_x_, p.x);
            min_y_ = std::min(min_y_, p.y);
        }
        for (int i = 0; i < static_cast<int>(pts.size()); ++i) cells_[key(cell_of(pts[i]))].push_back(i);
    }

    void query(int i, std::vector<int>& out) const {
        out.clear();
        const auto& p = pts_[i];
        if (!opt_.use_grid) {
            for (int j = 0; j < static_cast<int>(pts_.size()); ++j)
                if (within(p, pts_[j], opt_.eps, opt_.metric)) out.push_back(j);
            return;
        }
        // Cells are >= eps wide, so every neighbour lies in the 3x3 block around p's cell.
        const cv::Point2i c = cell_of(p);
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                const auto it = cells_.find(key({c.x + dx, c.y + dy}));
                if (it == cells_.end()) continue;
                for (int j : it->second)
                    if (within(p, pts_[j], opt_.eps, opt_.metric)) out.push_back(j);
            }
    }

private:
    cv::Point2i cell_of(const cv::Point2d& p) const {
        return {static_cast<int>(std::floor((p.x - min_x_) / cell_)),
                static_cast<int>(std::floor((p.y - min_y_) / cell_))};
    }
    static long long key(const cv::Point2i& c) {
        return (static_cast<long long>(c.y) << 32) ^ static_cast<unsigned int>(c.x);
    }

    const std::vector<cv::Point2d>& pts_;
    DbscanOptions opt_;
    double cell_;
    double min_x_ = 0, min_y_ = 0;
    std::unordered_map<long long, std::vector<int>> cells_;
};

}  // namespace

double rescaled_eps(const std::vector<cv::Point2d>& points, double eps, Metric metric) {
    if (points.size() < 2) return eps;
    double d_min = 1e300, d_max = 0;
    for (size_t i = 0; i < points.size(); ++i)
        for (size_t j = i + 1; j < points.size(); ++j) {
            const double d = distance(points[i], points[j], metric);
            d_min = std::min(d_min, d);
            d_max = std::max(d_max, d);
        }
    return (d_max - d_min) * eps + d_min;
}

std::vector<int> dbscan(const std::vector<cv::Point2d>& points, const DbscanOptions& options) {
    constexpr int kUnvisited = -2, kQueued = -3;
    const int n = static_cast<int>(points.size());
    std::vector<int> label(n, kUnvisited);
    const NeighbourIndex index(points, options);
    std::vector<int> neighbours;
    int next_cluster = 0;
    for (int i = 0; i < n; ++i) {
        if (label[i] != kUnvisited) continue;
        index.query(i, neighbours);
        if (static_cast<int>(neighbours.size()) < options.min_points) {
            label[i] = kNoise;
            continue;
        }
        // Breadth-first expansion. A point enters the queue at most once: noise reached
        // from a core point becomes a border point at once; unvisited points are marked
        // queued (later pushes of them would be no-ops in the textbook algorithm).
        const int cluster = next_cluster++;
        label[i] = cluster;
        std::vector<int> queue;
        auto enqueue = [&](const std::vector<int>& around) {
            for (int q : around) {
                if (label[q] == kNoise) label[q] = cluster;
                else if (label[q] == kUnvisited) {
                    label[q] = kQueued;
                    queue.push_back(q);
                }
            }
        };
        enqueue(neighbours);
        for (size_t head = 0; head < queue.size(); ++head) {
            const int q = queue[head];
            label[q] = cluster;
            index.query(q, neighbours);
            if (static_cast<int>(neighbours.size()) >= options.min_points) enqueue(neighbours);
        }
    }
    return label;
}

}  // namespace refdet
