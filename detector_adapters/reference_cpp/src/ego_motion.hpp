// Stage 3: the camera's inter-frame motion T_t^{t-1} (frame t pixels -> frame t-1 pixels)
// as a full homography: least median of squares over the LK matches, outliers pruned,
// Levenberg-Marquardt refinement on the inliers (cv::findHomography with cv::LMEDS does
// all three: LMedS sampling, inlier mask from the median residual, LM refinement).
// homography_method = ransac samples with RANSAC instead (ours, for speed); OpenCV seeds its
// sampler with a fixed state on every call, so both methods are deterministic.
// homography_method = ransac_dlt: our own RANSAC and least-squares refit (homography_fit.hpp),
// no LM step (ours, for speed), also seeded alike on every call.
#pragma once
#include <optional>
#include <string>
#include <vector>
#include <opencv2/core.hpp>

#include "feature_tracker.hpp"
#include "geometry.hpp"
#include "params.hpp"

namespace refdet {

struct EgoMotion {
    cv::Matx33d t_to_prev = cv::Matx33d::eye();  // T_t^{t-1}
    std::vector<unsigned char> inlier;           // per match
};

class EgoMotionEstimator {
public:
    explicit EgoMotionEstimator(const Params& params);
    // Empty with `failure` set when the matches do not exceed min_matches, when there is no
    // homography or a degenerate one (not invertible), and, when those tests are on, when
    // fewer than homography_min_inliers survive the pruning or a corner of the `frame`
    // moves by more than homography_max_shift of its diagonal. With homography_exclude_tracks,
    // matches whose frame t-1 point lies in one of `movers` (frame t-1 pixels, grown by
    // homography_exclude_margin) are not fitted, unless too few matches would remain.
    std::optional<EgoMotion> estimate(const FeatureMatches& matches, cv::Size frame, std::string& failure,
                                      const std::vector<Box>& movers = {}) const;

private:
    // Per match, whether the fit leaves it out (homography_exclude_tracks,
    // homography_grid_columns); empty when every match is fitted, also when too few would remain.
    std::vector<bool> left_out_of_fit(const FeatureMatches& matches, cv::Size frame, const std::vector<Box>& movers) const;

    cv::Mat fitted_homography(const FeatureMatches& fit, cv::Mat& mask) const;

    const Params& params_;
    int method_;              // cv::LMEDS or cv::RANSAC, from homography_method
    double ransac_px_;        // inlier threshold; LMedS takes its own from the median
    bool own_ransac_ = false; // homography_method = ransac_dlt: fit_homography_ransac_dlt, not OpenCV
};

}  // namespace refdet
