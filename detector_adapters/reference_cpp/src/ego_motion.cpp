#include "ego_motion.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/calib3d.hpp>

#include "geometry.hpp"

namespace refdet {
namespace {

// Our optional checks (homography_min_inliers, homography_max_shift); a limit of 0 = no test.
bool enough_inliers(const std::vector<unsigned char>& inlier, int minimum, std::string& failure) {
    const int inliers = static_cast<int>(std::count_if(inlier.begin(), inlier.end(), [](unsigned char v) { return v != 0; }));
    if (minimum == 0 || inliers >= minimum) return true;
    failure = "motion estimation failed: " + std::to_string(inliers) + " inliers < homography_min_inliers " +
              std::to_string(minimum);
    return false;
}

bool moves_corners_within(const cv::Matx33d& t, cv::Size frame, double max_shift, std::string& failure) {
    if (max_shift == 0) return true;
    const double diagonal = std::hypot(frame.width, frame.height);
    const cv::Point2d corners[4] = {{0, 0}, {double(frame.width), 0}, {0, double(frame.height)},
                                    {double(frame.width), double(frame.height)}};
    for (const auto& c : corners) {
        if (cv::norm(apply_homography(t, c) - c) > max_shift * diagonal) {
            char limit[32];
            std::snprintf(limit, sizeof limit, "%g", max_shift);
            failure = std::string("motion estimation failed: homography moves a frame corner by more than ") +
                      limit + " of the diagonal";
            return false;
        }
    }
    return true;
}

}  // namespace

EgoMotionEstimator::EgoMotionEstimator(const Params& params)
    : params_(params), method_(cv::LMEDS), ransac_px_(3.0) {
    if (params.homography_method == "ransac") {
        method_ = cv::RANSAC;
        ransac_px_ = params.homography_ransac_px;
    } else if (params.homography_method != "lmeds") {
        throw unknown_choice("homography_method", params.homography_method);
    }
}

std::optional<EgoMotion> EgoMotionEstimator::estimate(const FeatureMatches& matches, cv::Size frame,
                                                      std::string& failure) const {
    const int n = static_cast<int>(matches.cur.size());
    if (n <= params_.min_matches) {
        failure = "motion estimation failed: " + std::to_string(n) + " feature matches, not more than min_matches " +
                  std::to_string(params_.min_matches);
        return std::nullopt;
    }
    EgoMotion out;
    if (!params_.ego_motion) {
        out.inlier.assign(n, 1);
        return out;
    }
    cv::Mat mask;
    const cv::Mat h = cv::findHomography(matches.cur, matches.prev, method_, ransac_px_, mask,
                                         params_.homography_max_iters, params_.homography_confidence);
    if (h.empty()) {
        failure = "motion estimation failed: no homography from " + std::to_string(n) + " matches";
        return std::nullopt;
    }
    out.t_to_prev = cv::Matx33d(h);
    if (!is_usable_homography(out.t_to_prev)) {
        failure = "motion estimation failed: degenerate homography";
        return std::nullopt;
    }
    out.inlier.assign(mask.ptr<unsigned char>(), mask.ptr<unsigned char>() + n);
    if (!enough_inliers(out.inlier, params_.homography_min_inliers, failure) ||
        !moves_corners_within(out.t_to_prev, frame, params_.homography_max_shift, failure))
        return std::nullopt;
    return out;
}

}  // namespace refdet
