// Stage 5: salient moving objects. DBSCAN over the tracked feature points (frame t), then
// per cluster: drop members with D^t < member_min_motion, fit the axis-aligned box that
// covers the rest's pixels ([floor(min), floor(max) + 1)), prune it by size and by its mean
// motion per pixel D_avg (Eq. 1), and only then inflate the kept box (box_inflate_w/h).
// D^t is read at a point mapped into frame t-1.
#pragma once
#include <memory>
#include <optional>
#include <vector>

#include "dbscan.hpp"
#include "ego_motion.hpp"
#include "feature_tracker.hpp"
#include "geometry.hpp"
#include "motion_image.hpp"
#include "params.hpp"

namespace refdet {

struct Observation {
    Box box;             // frame t pixels
    double mean_motion;  // D_avg of the box (Eq. 1)
};

// The stage's swappable decisions, each picked once, from Params, when the stage is built;
// name() is the params value a strategy implements. Factories throw ConfigError for an
// unknown value.

// dbscan_normalise: the coordinates DBSCAN sees for the frame t points.
class PointNormalisation {
public:
    virtual ~PointNormalisation() = default;
    virtual const char* name() const = 0;
    virtual std::vector<cv::Point2d> apply(const std::vector<cv::Point2f>& points, cv::Size frame) const = 0;
};
std::unique_ptr<const PointNormalisation> make_point_normalisation(const Params& params);

// box_size_test: whether a fitted box (before inflation) has an object's size; the limits
// are read from the Params the strategy was made with.
class BoxSizeTest {
public:
    virtual ~BoxSizeTest() = default;
    virtual const char* name() const = 0;
    virtual bool fits(const Box& box) const = 0;
};
std::unique_ptr<const BoxSizeTest> make_box_size_test(const Params& params);

// dbscan_metric as DBSCAN's enumeration.
Metric dbscan_metric_of(const Params& params);

class SalientDetector {
public:
    // brute_force = true: the reference path, DBSCAN without the grid index.
    SalientDetector(const Params& params, bool brute_force);
    // eps_px: DBSCAN on pixel coordinates, L2, this eps, no rescaling (dbscan_eps_metres with
    // platform facts); nullopt: the configured normalisation, metric and eps.
    // clusters_found (when given): how many DBSCAN clusters the frame's points formed.
    std::vector<Observation> detect(const FeatureMatches& matches, const EgoMotion& motion,
                                    const MotionImage& d, cv::Size frame,
                                    std::optional<double> eps_px = std::nullopt,
                                    int* clusters_found = nullptr) const;

    // The observation for a cluster whose kept members span `members` (frame t pixels):
    // the size and D_avg tests on that box, then the inflation; empty when rejected.
    std::optional<Observation> observe(const Box& members, const EgoMotion& motion, const MotionImage& d,
                                       cv::Size frame) const;

private:
    // observe() with integer_geometry: the library's cv::Rect arithmetic.
    std::optional<Observation> observe_integer(const Box& members, const MotionImage& d, cv::Size frame) const;
    // The points DBSCAN sees: all tracked features, or only outliers / moving ones.
    std::vector<cv::Point2f> candidates(const FeatureMatches& matches, const EgoMotion& motion,
                                        const MotionImage& d) const;
    std::vector<int> cluster(const std::vector<cv::Point2f>& points, cv::Size frame, std::optional<double> eps_px) const;
    bool moving(const cv::Point2f& p_t, const EgoMotion& motion, const MotionImage& d) const;
    // The box's D_avg (Eq. 1, read over box_prev, the box in frame t-1 pixels) when the box
    // passes the size test and D_avg >= box_min_mean_motion; else nothing.
    std::optional<double> kept_mean_motion(const Box& box, const Box& box_prev, const MotionImage& d) const;

    const Params& params_;
    bool brute_force_;
    std::unique_ptr<const PointNormalisation> normalisation_;
    std::unique_ptr<const BoxSizeTest> size_test_;
    Metric metric_;
};

}  // namespace refdet
