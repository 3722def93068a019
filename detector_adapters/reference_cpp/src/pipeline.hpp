// The detector of Fig. 2: one object owning one instance of every stage, fed frames in
// order. Time advances by (frame index difference) / fps, never by the wall clock. N (the
// window, the homography ring and each track's history) is history_frames when set, else
// round(window_seconds * fps). Each stage picks its strategies (one per enumeration
// parameter: corner_order, motion_accumulation, dbscan_normalise, dbscan_metric,
// box_size_test, kalman_model, kalman_anchor, assign_to, new_tracks) once, when it is built,
// so the per-frame code compares no strings; changing Params after that does not swap them.
#pragma once
#include <optional>
#include <string>
#include <vector>
#include <opencv2/core.hpp>

#include "ego_motion.hpp"
#include "feature_tracker.hpp"
#include "geometry.hpp"
#include "gesture_classifier.hpp"
#include "motion_image.hpp"
#include "params.hpp"
#include "platform.hpp"
#include "salient_detector.hpp"
#include "track_bank.hpp"

namespace refdet {

// Milliseconds per stage for one frame (the rows of the paper's Table V, split finer).
struct StageTimes {
    double preprocess = 0, features = 0, homography = 0, motion_image = 0, salient = 0,
           tracking = 0, periodicity = 0, total = 0;
};

struct FrameResult {
    std::vector<TrackReport> tracks;  // ascending id
    std::string skipped;              // non-empty: the frame was not processed, and why
    std::optional<cv::Matx33d> t_to_prev;  // report_homography: T_t^{t-1}, this frame -> previous
    std::optional<int> clusters;           // report_clusters: DBSCAN clusters formed
    std::optional<int> boxes_kept;         // report_clusters: cluster boxes that passed the box tests
    StageTimes times;
};

enum class Clock { Wall, ThreadCpu };

struct PathOptions {
    bool reference = false;     // straightforward implementations instead of the fast ones
    Clock clock = Clock::Wall;  // what timings_ms measures
};

// The Kalman step for `frames` input frames since the tracks were last updated (the frames
// between were skipped: their motion estimate failed): kalman_frame_seconds (or 1/fps) per
// frame, or with kalman_skipped_frame_seconds >= 0 one such step plus that much per skipped frame.
double kalman_step_seconds(const Params& params, double fps, int frames);

class Pipeline {
public:
    Pipeline(const Params& params, double fps, PathOptions path);
    Pipeline(const Pipeline&) = delete;  // the stages hold references to params_
    Pipeline& operator=(const Pipeline&) = delete;
    // `bgr`: an 8-bit 1-, 3- or 4-channel frame; `index`: its position in the input.
    FrameResult process(const cv::Mat& bgr, int index);
    int window() const { return window_; }
    // What the drone knows about itself (protocol 2); used only by parameters that ask for it.
    void set_platform(PlatformFacts facts) { platform_ = std::move(facts); }

private:
    void reset_history();

    Params params_;
    PathOptions path_;
    double fps_;
    int window_;
    FeatureTracker features_;
    EgoMotionEstimator ego_motion_;
    MotionImage motion_image_;
    SalientDetector salient_;
    TrackBank tracks_;
    GestureClassifier classifier_;
    HomographyRing ring_;
    PlatformFacts platform_;
    cv::Mat prev_grey_;
    std::optional<int> prev_index_;     // the previous input frame
    std::optional<int> tracked_index_;  // the last frame that ran the tracking stage
};

}  // namespace refdet
