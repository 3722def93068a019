// Stages 1-2: FAST corners in the current grey frame, pyramidal Lucas-Kanade from the
// previous frame's corners into the current frame.
#pragma once
#include <memory>
#include <vector>
#include <opencv2/core.hpp>

#include "params.hpp"

namespace refdet {

struct FeatureMatches {
    std::vector<cv::Point2f> prev;  // frame t-1 pixels
    std::vector<cv::Point2f> cur;   // frame t pixels, same index = same feature
};

// corner_order: which of FAST's corners are kept, in which order. Strategies are picked once,
// from Params, when the stage is built; each one's name() is the params value it implements.
class CornerOrder {
public:
    virtual ~CornerOrder() = default;
    virtual const char* name() const = 0;
    // At most max_features of `keypoints` (FAST's output, in its order), as points.
    virtual std::vector<cv::Point2f> select(std::vector<cv::KeyPoint> keypoints, int max_features) const = 0;
};
// Corners kept per frame of this size: max_features, or fewer on small frames when
// max_features_per_kpx is set.
int corner_budget(const Params& params, cv::Size frame);
// LK pyramid levels above the base for a frame: lk_levels, fewer when lk_min_top_width > 0
// and the top level would be narrower than it (never below 0).
int lk_levels_for(const Params& params, cv::Size frame);
// The strategy for params.corner_order; throws ConfigError for an unknown value.
std::unique_ptr<const CornerOrder> make_corner_order(const Params& params);

class FeatureTracker {
public:
    // fast_path = false: the reference path. LK builds both pyramids itself each frame, and
    // the FAST threshold halving runs FAST once per threshold. The fast path keeps each
    // frame's pyramid for the next and runs FAST once at the threshold the last frame's
    // halving stopped at, again at the floor only when it goes lower (same corners).
    FeatureTracker(const Params& params, bool fast_path);
    // Tracks the previous frame's corners into `grey` (none on the first frame), then
    // detects this frame's corners for the next call.
    FeatureMatches track(const cv::Mat& grey);
    void reset();

private:
    std::vector<cv::Point2f> detect(const cv::Mat& grey);
    std::vector<cv::KeyPoint> halving_by_passes(const cv::Mat& grey, int budget) const;
    std::vector<cv::KeyPoint> halving_from_last_stop(const cv::Mat& grey, int budget);

    const Params& params_;
    bool fast_path_;
    std::unique_ptr<const CornerOrder> corner_order_;
    cv::Mat prev_grey_;
    std::vector<cv::Mat> prev_pyramid_;
    std::vector<cv::Point2f> prev_corners_;
    int last_stop_ = 0;  // the threshold the last frame's halving stopped at (0: none yet, the floor)
};

}  // namespace refdet
