#include "salient_detector.hpp"

#include <algorithm>
#include <cmath>

#include "dbscan.hpp"

namespace refdet {
namespace {

// Each point as ((x - x_min) / x_range, (y - y_min) / y_range).
std::vector<cv::Point2d> scaled(const std::vector<cv::Point2f>& pts, double x_min, double y_min,
                                double x_range, double y_range) {
    std::vector<cv::Point2d> out;
    out.reserve(pts.size());
    for (const auto& p : pts) out.emplace_back((p.x - x_min) / x_range, (p.y - y_min) / y_range);
    return out;
}

// minmax (library): per axis, min-max over the frame's points (a range of 0 counts as 1).
class MinMaxNormalisation final : public PointNormalisation {
public:
    const char* name() const override { return "minmax"; }
    std::vector<cv::Point2d> apply(const std::vector<cv::Point2f>& pts, cv::Size) const override {
        if (pts.empty()) return {};
        double x_min = pts[0].x, y_min = pts[0].y, x_max = pts[0].x, y_max = pts[0].y;
        for (const auto& p : pts) {
            x_min = std::min<double>(x_min, p.x);
            y_min = std::min<double>(y_min, p.y);
            x_max = std::max<double>(x_max, p.x);
            y_max = std::max<double>(y_max, p.y);
        }
        return scaled(pts, x_min, y_min, x_max > x_min ? x_max - x_min : 1.0, y_max > y_min ? y_max - y_min : 1.0);
    }
};

// image (ours): x / W, y / H.
class ImageNormalisation final : public PointNormalisation {
public:
    const char* name() const override { return "image"; }
    std::vector<cv::Point2d> apply(const std::vector<cv::Point2f>& pts, cv::Size frame) const override {
        return scaled(pts, 0, 0, frame.width, frame.height);
    }
};

// area (paper, as it reads): S_min <= w * h <= S_max, S = W x H.
class AreaTest final : public BoxSizeTest {
public:
    explicit AreaTest(const Params& params) : params_(params) {}
    const char* name() const override { return "area"; }
    bool fits(const Box& b) const override {
        const double area = b.width() * b.height();
        return area >= static_cast<double>(params_.box_min_w) * params_.box_min_h &&
               area <= static_cast<double>(params_.box_max_w) * params_.box_max_h;
    }

private:
    const Params& params_;
};

// sides (library): W_min <= w <= W_max and H_min <= h <= H_max.
class SidesTest final : public BoxSizeTest {
public:
    explicit SidesTest(const Params& params) : params_(params) {}
    const char* name() const override { return "sides"; }
    bool fits(const Box& b) const override {
        return b.width() >= params_.box_min_w && b.height() >= params_.box_min_h &&
               b.width() <= params_.box_max_w && b.height() <= params_.box_max_h;
    }

private:
    const Params& params_;
};

}  // namespace

std::unique_ptr<const PointNormalisation> make_point_normalisation(const Params& params) {
    if (params.dbscan_normalise == "minmax") return std::make_unique<MinMaxNormalisation>();
    if (params.dbscan_normalise == "image") return std::make_unique<ImageNormalisation>();
    throw unknown_choice("dbscan_normalise", params.dbscan_normalise);
}

std::unique_ptr<const BoxSizeTest> make_box_size_test(const Params& params) {
    if (params.box_size_test == "area") return std::make_unique<AreaTest>(params);
    if (params.box_size_test == "sides") return std::make_unique<SidesTest>(params);
    throw unknown_choice("box_size_test", params.box_size_test);
}

Metric dbscan_metric_of(const Params& params) {
    if (params.dbscan_metric == "l1") return Metric::L1;
    if (params.dbscan_metric == "l2") return Metric::L2;
    throw unknown_choice("dbscan_metric", params.dbscan_metric);
}

SalientDetector::SalientDetector(const Params& params, bool brute_force)
    : params_(params),
      brute_force_(brute_force),
      normalisation_(make_point_normalisation(params)),
      size_test_(make_box_size_test(params)),
      metric_(dbscan_metric_of(params)) {}

std::optional<double> SalientDetector::kept_mean_motion(const Box& b, const Box& b_prev, const MotionImage& d) const {
    if (!size_test_->fits(b)) return std::nullopt;  // first: D is not read for a box that fails
    const double mean_motion = d.mean_in(b_prev);
    if (mean_motion < params_.box_min_mean_motion) return std::nullopt;
    return mean_motion;
}

bool SalientDetector::moving(const cv::Point2f& p, const EgoMotion& motion, const MotionImage& d) const {
    if (params_.integer_geometry)
        return d.at(cv::Point2d(std::round(p.x), std::round(p.y))) >= params_.member_min_motion;
    return d.at(apply_homography(motion.t_to_prev, cv::Point2d(p.x, p.y))) >= params_.member_min_motion;
}

std::vector<cv::Point2f> SalientDetector::candidates(const FeatureMatches& matches, const EgoMotion& motion,
                                                     const MotionImage& d) const {
    std::vector<cv::Point2f> points;
    for (size_t i = 0; i < matches.cur.size(); ++i) {
        if (params_.cluster_outliers_only && motion.inlier[i]) continue;
        if (params_.cluster_moving_only && !moving(matches.cur[i], motion, d)) continue;
        points.push_back(matches.cur[i]);
    }
    return points;
}

std::vector<int> SalientDetector::cluster(const std::vector<cv::Point2f>& points, cv::Size frame,
                                          std::optional<double> eps_px) const {
    DbscanOptions options;
    options.min_points = params_.dbscan_min_points;
    options.use_grid = !brute_force_;
    if (eps_px) {
        const std::vector<cv::Point2d> pixels(points.begin(), points.end());
        options.metric = Metric::L2;
        options.eps = *eps_px;
        return dbscan(pixels, options);
    }
    const std::vector<cv::Point2d> normalised_points = normalisation_->apply(points, frame);
    options.metric = metric_;
    options.eps = params_.dbscan_eps_rescale ? rescaled_eps(normalised_points, params_.dbscan_eps, options.metric)
                                             : params_.dbscan_eps;
    return dbscan(normalised_points, options);
}

std::optional<Observation> SalientDetector::observe_integer(const Box& members, const MotionImage& d,
                                                            cv::Size frame) const {
    // The members' box clamped to [0, W-1] x [0, H-1] (corners, as the library clamps), tested,
    // then inflated about its corner in integers (truncated) and clamped to the frame.
    const Box r{std::clamp(members.x0, 0.0, frame.width - 1.0), std::clamp(members.y0, 0.0, frame.height - 1.0),
                std::clamp(members.x1, 0.0, frame.width - 1.0), std::clamp(members.y1, 0.0, frame.height - 1.0)};
    const std::optional<double> mean_motion = kept_mean_motion(r, r, d);
    if (!mean_motion) return std::nullopt;
    const int w = static_cast<int>(r.width()), h = static_cast<int>(r.height());
    const int x = static_cast<int>(r.x0 - params_.box_inflate_w / 2 * w);
    const int y = static_cast<int>(r.y0 - params_.box_inflate_h / 2 * h);
    const int grown_w = static_cast<int>(w * (1 + params_.box_inflate_w));
    const int grown_h = static_cast<int>(h * (1 + params_.box_inflate_h));
    const Box b{std::clamp<double>(x, 0, frame.width), std::clamp<double>(y, 0, frame.height),
                std::clamp<double>(x + grown_w, 0, frame.width), std::clamp<double>(y + grown_h, 0, frame.height)};
    return Observation{b, *mean_motion};
}

std::optional<Observation> SalientDetector::observe(const Box& members, const EgoMotion& motion,
                                                    const MotionImage& d, cv::Size frame) const {
    if (params_.integer_geometry) return observe_integer(members, d, frame);
    const std::optional<double> mean_motion = kept_mean_motion(members, apply_homography(motion.t_to_prev, members), d);
    if (!mean_motion) return std::nullopt;
    const double grow_w = members.width() * params_.box_inflate_w / 2;
    const double grow_h = members.height() * params_.box_inflate_h / 2;
    const Box b{std::max(0.0, members.x0 - grow_w), std::max(0.0, members.y0 - grow_h),
                std::min<double>(frame.width, members.x1 + grow_w), std::min<double>(frame.height, members.y1 + grow_h)};
    return Observation{b, *mean_motion};
}

std::vector<Observation> SalientDetector::detect(const FeatureMatches& matches, const EgoMotion& motion,
                                                 const MotionImage& d, cv::Size frame,
                                                 std::optional<double> eps_px, int* clusters_found) const {
    const std::vector<cv::Point2f> points = candidates(matches, motion, d);
    const std::vector<int> label = cluster(points, frame, eps_px);
    const int clusters = label.empty() ? 0 : *std::max_element(label.begin(), label.end()) + 1;
    if (clusters_found) *clusters_found = clusters;

    std::vector<Box> boxes(clusters, Box{1e300, 1e300, -1e300, -1e300});
    std::vector<int> members(clusters, 0);
    for (size_t i = 0; i < points.size(); ++i) {
        if (label[i] == kNoise || !moving(points[i], motion, d)) continue;
        // The box covers the members' whole pixels: [floor(min), floor(max) + 1).
        const double x = std::floor(points[i].x), y = std::floor(points[i].y);
        Box& b = boxes[label[i]];
        b = {std::min(b.x0, x), std::min(b.y0, y), std::max(b.x1, x + 1), std::max(b.y1, y + 1)};
        ++members[label[i]];
    }
    std::vector<Observation> out;
    for (int c = 0; c < clusters; ++c) {
        if (members[c] == 0) continue;
        if (const auto observation = observe(boxes[c], motion, d, frame)) out.push_back(*observation);
    }
    return out;
}

}  // namespace refdet
