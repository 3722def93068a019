// Stage 5: salient moving objects. DBSCAN over the tracked feature points (frame t), then
// per cluster: drop members without motion in D^t, fit an axis-aligned box, prune by size
// and by the mean motion per pixel D_avg (Eq. 1).
#pragma once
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
    std::vector<Observation> detect(const FeatureMatches& matches, const EgoMotion& motion,
                                    const MotionImage& d, cv::Size frame) const;

private:
    std::vector<cv::Point2d> normalised(const std::vector<cv::Point2f>& pts, cv::Size frame) const;
    bool keep(const Box& box, double mean_motion) const;

    const Params& params_;
    bool brute_force_;
};

}  // namespace refdet
