#include "ego_motion.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <utility>
#include <opencv2/calib3d.hpp>

#include "geometry.hpp"
#include "homography_fit.hpp"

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

// Per match: whether its frame t-1 point lies in any of the grown boxes.
std::vector<bool> on_movers(const FeatureMatches& matches, const std::vector<Box>& movers, double margin) {
    std::vector<Box> grown;
    for (const Box& b : movers) {
        const double dx = margin * b.width(), dy = margin * b.height();
        grown.push_back({b.x0 - dx, b.y0 - dy, b.x1 + dx, b.y1 + dy});
    }
    std::vector<bool> out(matches.prev.size(), false);
    for (std::size_t i = 0; i < matches.prev.size(); ++i) {
        const cv::Point2f& p = matches.prev[i];
        out[i] = std::any_of(grown.begin(), grown.end(),
                             [&p](const Box& b) { return p.x >= b.x0 && p.x <= b.x1 && p.y >= b.y0 && p.y <= b.y1; });
    }
    return out;
}

// Per match: false for the first `per_cell` matches (in their order) whose frame t-1 point
// falls in each `cell` x `cell` square, true for the rest.
std::vector<bool> beyond_cell_quota(const FeatureMatches& matches, double cell, int per_cell, const std::vector<bool>& skip) {
    std::map<std::pair<int, int>, int> taken;
    std::vector<bool> out(matches.prev.size(), true);
    for (std::size_t i = 0; i < matches.prev.size(); ++i) {
        if (!skip.empty() && skip[i]) continue;
        const cv::Point2f& p = matches.prev[i];
        int& count = taken[{static_cast<int>(std::floor(p.x / cell)), static_cast<int>(std::floor(p.y / cell))}];
        if (count < per_cell) {
            ++count;
            out[i] = false;
        }
    }
    return out;
}

FeatureMatches without(const FeatureMatches& matches, const std::vector<bool>& left_out) {
    FeatureMatches kept;
    for (std::size_t i = 0; i < matches.cur.size(); ++i) {
        if (left_out[i]) continue;
        kept.cur.push_back(matches.cur[i]);
        kept.prev.push_back(matches.prev[i]);
    }
    return kept;
}

// Per match: the fit's inlier flag for the fitted ones (`mask`, in their order), and for
// those left out whether t_to_prev maps them within `max_px` of where LK found them.
std::vector<unsigned char> inliers_of_all(const FeatureMatches& matches, const std::vector<bool>& left_out,
                                          const cv::Mat& mask, const cv::Matx33d& t_to_prev, double max_px) {
    std::vector<unsigned char> inlier(matches.cur.size(), 0);
    int next_fitted = 0;
    for (std::size_t i = 0; i < matches.cur.size(); ++i) {
        if (!left_out[i]) {
            inlier[i] = mask.at<unsigned char>(next_fitted++);
        } else {
            const cv::Point2d moved = apply_homography(t_to_prev, cv::Point2d(matches.cur[i]));
            inlier[i] = cv::norm(moved - cv::Point2d(matches.prev[i])) <= max_px ? 1 : 0;
        }
    }
    return inlier;
}

}  // namespace

std::vector<bool> EgoMotionEstimator::left_out_of_fit(const FeatureMatches& matches, cv::Size frame,
                                                      const std::vector<Box>& movers) const {
    std::vector<bool> left_out;
    if (params_.homography_exclude_tracks && !movers.empty())
        left_out = on_movers(matches, movers, params_.homography_exclude_margin);
    if (params_.homography_grid_columns > 0) {
        const double cell = std::max(1.0, static_cast<double>(frame.width) / params_.homography_grid_columns);
        left_out = beyond_cell_quota(matches, cell, params_.homography_per_cell, left_out);
    }
    const auto kept = std::count(left_out.begin(), left_out.end(), false);
    if (!left_out.empty() && kept <= params_.min_matches) left_out.clear();
    return left_out;
}

EgoMotionEstimator::EgoMotionEstimator(const Params& params)
    : params_(params), method_(cv::LMEDS), ransac_px_(3.0) {
    if (params.homography_method == "ransac" || params.homography_method == "ransac_dlt") {
        method_ = cv::RANSAC;
        ransac_px_ = params.homography_ransac_px;
        own_ransac_ = params.homography_method == "ransac_dlt";
    } else if (params.homography_method != "lmeds") {
        throw unknown_choice("homography_method", params.homography_method);
    }
}

// T_t^{t-1} from the fitted matches (frame t points onto frame t-1 points) and its inlier
// mask over them; empty when there is none.
cv::Mat EgoMotionEstimator::fitted_homography(const FeatureMatches& fit, cv::Mat& mask) const {
    if (!own_ransac_)
        return cv::findHomography(fit.cur, fit.prev, method_, ransac_px_, mask, params_.homography_max_iters,
                                  params_.homography_confidence);
    const RansacDltOptions options{ransac_px_, params_.homography_max_iters, params_.homography_confidence};
    const std::optional<HomographyFit> found = fit_homography_ransac_dlt(fit.cur, fit.prev, options);
    if (!found) return {};
    mask = cv::Mat(found->inlier, true);
    return cv::Mat(found->h);
}

std::optional<EgoMotion> EgoMotionEstimator::estimate(const FeatureMatches& matches, cv::Size frame,
                                                      std::string& failure, const std::vector<Box>& movers) const {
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
    const std::vector<bool> left_out = left_out_of_fit(matches, frame, movers);
    const FeatureMatches fitted = left_out.empty() ? FeatureMatches{} : without(matches, left_out);
    const FeatureMatches& fit = left_out.empty() ? matches : fitted;
    cv::Mat mask;
    const cv::Mat h = fitted_homography(fit, mask);
    if (h.empty()) {
        failure = "motion estimation failed: no homography from " + std::to_string(n) + " matches";
        return std::nullopt;
    }
    out.t_to_prev = cv::Matx33d(h);
    if (!is_usable_homography(out.t_to_prev)) {
        failure = "motion estimation failed: degenerate homography";
        return std::nullopt;
    }
    if (left_out.empty()) out.inlier.assign(mask.ptr<unsigned char>(), mask.ptr<unsigned char>() + n);
    else out.inlier = inliers_of_all(matches, left_out, mask, out.t_to_prev, ransac_px_);
    if (!enough_inliers(out.inlier, params_.homography_min_inliers, failure) ||
        !moves_corners_within(out.t_to_prev, frame, params_.homography_max_shift, failure))
        return std::nullopt;
    return out;
}

}  // namespace refdet
