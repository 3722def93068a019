// Stage 3, homography_method = ransac_dlt (ours, for speed): a homography fitted without
// OpenCV's estimator framework. RANSAC draws 4 matches at a time from a sampler seeded
// with the same constant on every call (so a frame's fit depends only on its matches),
// solves the 4-point homography exactly (8x8 elimination, h33 = 1), counts the matches it
// maps within the threshold, and stops once `confidence` says a better consensus is
// unlikely. The best consensus is then refitted by least squares (Hartley-normalised DLT:
// the smallest eigenvector of A^T A) and the inliers taken again from the refit; there is
// no Levenberg-Marquardt step. cv::findHomography with RANSAC does the same sampling
// through a generic registrator, a 9x9 eigen-decomposition per sample and an LM refinement
// afterwards, most of its time on the few hundred matches of a small frame.
#pragma once
#include <optional>
#include <vector>
#include <opencv2/core.hpp>

namespace refdet {

struct HomographyFit {
    cv::Matx33d h;                       // maps `from` points onto `to` points
    std::vector<unsigned char> inlier;   // per match, 1 within threshold_px of the refit
};

struct RansacDltOptions {
    double threshold_px = 2.0;   // reprojection error (in `to` pixels) below which a match is an inlier
    int max_iters = 2000;        // samples drawn at most
    double confidence = 0.995;   // stop when a better consensus is this unlikely
};

// Empty when fewer than 4 matches are given or no sample gives a usable consensus (4 or
// more inliers). `from` and `to` have the same length: match i is from[i] -> to[i].
std::optional<HomographyFit> fit_homography_ransac_dlt(const std::vector<cv::Point2f>& from,
                                                       const std::vector<cv::Point2f>& to,
                                                       const RansacDltOptions& options);

// The 4-point homography mapping from[i] onto to[i] exactly (h33 = 1); empty when the
// points are degenerate (three on a line, or a singular system).
std::optional<cv::Matx33d> homography_from_4(const cv::Point2d from[4], const cv::Point2d to[4]);

// Least-squares homography over the matches whose `use` flag is set (normalised DLT);
// empty when fewer than 4 are set or the fit is degenerate.
std::optional<cv::Matx33d> homography_least_squares(const std::vector<cv::Point2f>& from,
                                                    const std::vector<cv::Point2f>& to,
                                                    const std::vector<unsigned char>& use);

}  // namespace refdet
