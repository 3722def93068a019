// motion_sparse (ours, for speed): the motion image D^t of MotionImage, in frame t-1 pixels,
// evaluated only at the pixels that at() and mean_in() read, each at most once per frame.
//
// Per update k (frame t_k and t_k - 1), for a frame t_k - 1 pixel q:
//   warped_k(q) = frame t_k bilinearly sampled at T^{-1} q (T = T_{t_k}^{t_k - 1}), the sample
//                 point rounded to 1/32 px and weighted in whole numbers as OpenCV's
//                 INTER_LINEAR; no data (diff 0) unless its 2x2 footprint lies in the frame;
//   diff_k(q)   = |warped_k(q) - I^{t_k - 1}(q)|, kept only when > mean + sigmas * sigma of
//                 diff_k over the pixels (s/2 + i s, s/2 + j s), s from motion_stats_samples
//                 (stats_stride());
//   M(q)        = the K newest diffs' sum (16bit, or clamped at 127: 8bit_signed) / K, rounded
//                 (the diffs are not re-registered, as in MotionImage);
//   D(q)        = the mean of M over the blur's square around q, rounded, reflected at the
//                 frame's edges (OpenCV's BORDER_REFLECT_101).
// eager = true (the reference path): every pixel's D is computed in update(); the lazy and the
// eager evaluation give identical values.
#pragma once
#include <cstdint>
#include <deque>
#include <opencv2/core.hpp>
#include <vector>

#include "geometry.hpp"
#include "params.hpp"

namespace refdet {

class SparseMotion {
public:
    SparseMotion(const Params& params, bool eager);
    // As MotionImage::update: frame t, frame t-1, T_t^{t-1} in frame pixels.
    void update(const cv::Mat& grey_t, const cv::Mat& grey_prev, const cv::Matx33d& t_to_prev);
    void reset() { history_.clear(); }

    double at(const cv::Point2d& p_prev) const;  // D at a frame t-1 pixel (0 outside the image)
    double mean_in(const Box& box_prev) const;   // as MotionImage::mean_in
    cv::Mat image() const;                       // D at every pixel (tests, the reference path)
    double threshold_of_newest() const { return history_.empty() ? 0.0 : history_.back().threshold; }
    // s = floor(sqrt(frame pixels / motion_stats_samples)), at least 1 (1: every pixel).
    static int stats_stride(cv::Size frame, int samples);

private:
    struct Diff {  // one update's inputs, kept while it is among the K newest
        cv::Mat cur, prev;       // frames t_k and t_k - 1 (CV_8U)
        cv::Matx33d prev_to_cur; // T^{-1}: frame t_k - 1 pixels to frame t_k pixels
        double threshold = 0;
        std::vector<int16_t> kept;  // the thresholded diff per pixel once computed, else -1
    };
    int raw_diff(const Diff& d, int x, int y) const;  // |warped - prev| before the threshold
    int kept_diff(Diff& d, int x, int y) const;
    double threshold_for(const Diff& d) const;
    void ensure_mean(int x, int y) const;  // M(x, y) computed for this frame
    // M, then D, computed for this frame over [x0, x1) x [y0, y1), clipped to the frame.
    void ensure_means(int x0, int y0, int x1, int y1) const;
    void ensure_motion(int x0, int y0, int x1, int y1) const;
    int blurred(int x, int y) const;  // D(x, y) from M, valid around (x, y)

    const Params& params_;
    bool eager_;
    bool saturating_sum_;  // motion_accumulation = 8bit_signed
    int blur_radius_;
    mutable std::deque<Diff> history_;  // newest last; their `kept` caches fill as D is read
    cv::Size size_;
    // Per-pixel caches of M and D: stamp << 8 | value, valid when the stamp is frame_stamp_.
    mutable std::vector<uint16_t> mean_, motion_;
    uint32_t frame_stamp_ = 0;
};

}  // namespace refdet
