// Stage 5: salient moving objects. DBSCAN over the tracked feature points (frame t), then
// per cluster: drop members with D^t < member_min_motion, fit the axis-aligned box that
// covers the rest's pixels ([floor(min), floor(max) + 1)), prune it by size and by its mean
// motion per pixel D_avg (Eq. 1), and only then inflate the kept box (box_inflate_w/h).
// D^t is read at a point mapped into frame t-1.
#pragma once
#include <optional>
#include <vector>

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

class SalientDetector {
public:
    // brute_force = true: the reference path, DBSCAN without the grid index.
    SalientDetector(const Params& params, bool brute_force);
    // eps_px: DBSCAN on pixel coordinates, L2, this eps, no rescaling (dbscan_eps_metres with
    // platform facts); nullopt: the configured normalisation, metric and eps.
    std::vector<Observation> detect(const FeatureMatches& matches, const EgoMotion& motion,
                                    const MotionImage& d, cv::Size frame,
                                    std::optional<double> eps_px = std::nullopt) const;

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
    std::vector<cv::Point2d> normalised(const std::vector<cv::Point2f>& pts, cv::Size frame) const;
    bool moving(const cv::Point2f& p_t, const EgoMotion& motion, const MotionImage& d) const;
    bool keep(const Box& box, double mean_motion) const;

    const Params& params_;
    bool brute_force_;
};

}  // namespace refdet
