// Stage 4: the camera-independent inter-frame motion image D^t. I^t is warped into frame
// t-1 by T_t^{t-1}, so D^t is indexed by frame t-1 pixels: D^t = lowpass(threshold(
// |I*^t - I^{t-1}|)), zero where the warped frame has no data. The low-pass is the mean of
// the last K thresholded diffs (not re-registered), then an optional box blur; D is CV_8U.
// motion_max_width > 0 (ours, for speed): D is computed on both frames reduced by s (a
// power of two, INTER_AREA), with T conjugated to the reduced pixels and the blur's side
// divided by s; at() and mean_in() still take frame t-1 pixels and read D at p / s.
// motion_sparse (ours, for speed): D is a SparseMotion (sparse_motion.hpp), evaluated only
// where at() and mean_in() read it, on frames whose threshold statistic is taken on a grid
// sparser than every pixel; on smaller frames (stride 1) the whole diff is needed for the
// statistic anyway, and D is the dense one above, or with motion_small_stride s > 1 the dense
// D at every s-th pixel: pixel u of D is frame pixel s u (frame t-1 sampled there, frame t
// warped straight to those points at full resolution), read at p / s.
#pragma once
#include <deque>
#include <memory>
#include <opencv2/core.hpp>

#include "geometry.hpp"
#include "params.hpp"
#include "sparse_motion.hpp"

namespace refdet {

// motion_accumulation: how the CV_16U sum of the last K thresholded diffs becomes their
// CV_8U mean. Picked once, from Params, when the stage is built; name() is its params value.
class MotionAccumulation {
public:
    virtual ~MotionAccumulation() = default;
    virtual const char* name() const = 0;
    // mean = sum / count as CV_8U (rounded, saturated), after this accumulation's own rules.
    virtual void mean(const cv::Mat& sum, int count, cv::Mat& mean) const = 0;
};
// The strategy for params.motion_accumulation; throws ConfigError for an unknown value.
std::unique_ptr<const MotionAccumulation> make_motion_accumulation(const Params& params);

class MotionImage {
public:
    // use_integral = false: the reference path, box sums by visiting every pixel and the
    // temporal mean re-summed from the history each frame (not kept as a running sum).
    MotionImage(const Params& params, bool use_integral);
    // full_t: frame t; full_prev: frame t-1; full_t_to_prev: T_t^{t-1} in frame pixels.
    void update(const cv::Mat& full_t, const cv::Mat& full_prev, const cv::Matx33d& full_t_to_prev);
    void reset();

    // D as a CV_8U image, frame t-1 pixels reduced by scale() (motion_sparse: every pixel
    // evaluated, for tests).
    cv::Mat image() const;
    cv::Point2d scale() const { return scale_; }        // frame pixels per D pixel, x and y
    cv::Size frame_size() const { return frame_size_; } // of the frames D was made from
    // D at a frame t-1 pixel (0 outside the image).
    double at(const cv::Point2d& p_prev) const;
    // Eq. 1: sum of D over the box (frame t-1 pixels, clipped to the image) / its area.
    double mean_in(const Box& box_prev) const;

private:
    const Params& params_;
    bool use_integral_;
    std::unique_ptr<const MotionAccumulation> accumulation_;
    std::deque<cv::Mat> history_;  // thresholded diffs, newest last
    cv::Mat sum_;  // CV_16U sum of history_
    cv::Mat motion_, integral_;
    cv::Point2d scale_{1.0, 1.0};
    std::unique_ptr<SparseMotion> sparse_;  // motion_sparse only
    bool sparse_in_use_ = false;            // sparse_ and this frame size's stride > 1
    cv::Size frame_size_;
};

}  // namespace refdet
