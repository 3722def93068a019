// Stage 6: a bank of Kalman filters, one per tracked object, in current-frame pixels.
// Before each prediction a track's state is moved from frame t-1 into frame t by the
// inverse camera motion (T_t^{t-1})^{-1}; observations are assigned by the Hungarian
// algorithm; tracks unmatched for longer than the timeout are deleted (with
// timeout_every_frame = false only on frames that have observations). Each track keeps
// its last N mean-motion samples (Eq. 1) and box centres for the periodicity stage.
#pragma once
#include <deque>
#include <vector>
#include <opencv2/video/tracking.hpp>

#include "geometry.hpp"
#include "motion_image.hpp"
#include "params.hpp"
#include "salient_detector.hpp"

namespace refdet {

struct Track {
    int id = 0;
    cv::KalmanFilter filter;
    int misses = 0;                  // consecutive frames without an observation
    Box last_box;                    // box_of() after the last update, in that frame's pixels (never re-warped)
    std::deque<double> signal;       // D_avg of the track's box, oldest first
    std::deque<cv::Point2d> centres; // box centre in its own frame's pixels, oldest first
    std::deque<double> left, right;  // D_avg of the box's left / right half (symmetry_test only)
    std::deque<double> upper, lower; // D_avg of the box's upper / lower half (upper_motion_test only)
};

class TrackBank {
public:
    TrackBank(const Params& params, int window);
    // One frame: dt = seconds since the previous processed frame; t_to_prev = T_t^{t-1}.
    void update(const std::vector<Observation>& observations, const cv::Matx33d& t_to_prev,
                double dt, const MotionImage& d);
    void clear() { tracks_.clear(); }
    const std::vector<Track>& tracks() const { return tracks_; }
    Box box_of(const Track& track) const;  // from the filter's current state

private:
    // What assign() decided for an observation.
    static constexpr char kStartsTrack = 0, kUsed = 1, kUnused = 2;
    // Matches observations to tracks, corrects the matched ones and counts the misses;
    // returns each observation's fate (kUsed, kStartsTrack, or kUnused with new_tracks = outside_gate).
    std::vector<char> assign(const std::vector<Observation>& observations);
    std::vector<char> assign_outside_gate(const std::vector<Observation>& observations);
    static cv::Point2d integer_centre(const Box& b);  // x + w/2, y + h/2 in integers (cv::Rect's)
    void delete_stale();  // tracks unmatched for more than track_timeout_frames
    void warp_and_predict(Track& track, const cv::Matx33d& prev_to_t, double dt) const;
    std::vector<std::vector<double>> costs(const std::vector<Observation>& observations) const;
    Track make_track(const Box& box);
    cv::Mat measurement(const Box& box) const;
    cv::Point2d anchor_of(const Box& box) const;

    const Params& params_;
    int window_;
    bool acceleration_;
    int state_size_;
    int size_index_;  // index of w in the state; h follows
    int next_id_ = 1;
    cv::Size frame_;  // the motion image's size, for integer_geometry's clamping
    std::vector<Track> tracks_;
};

}  // namespace refdet
