// Stage 6: a bank of Kalman filters, one per tracked object, in current-frame pixels.
// Before each prediction a track's state is moved from frame t-1 into frame t by the
// inverse camera motion (T_t^{t-1})^{-1}; observations are assigned by the Hungarian
// algorithm; tracks unmatched for longer than the timeout are deleted (with
// timeout_every_frame = false only on frames that have observations). Each track keeps
// its last N mean-motion samples (Eq. 1) and box centres for the periodicity stage.
#pragma once
#include <cstddef>
#include <deque>
#include <memory>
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

class TrackBank;

// The bank's swappable decisions, each picked once, from Params, when the bank is built;
// name() is the params value a strategy implements. Factories throw ConfigError for an
// unknown value.

// kalman_model: the state's layout (x y, then velocity, acceleration if any, then w h) and
// its transition over dt seconds.
class KalmanModel {
public:
    virtual ~KalmanModel() = default;
    virtual const char* name() const = 0;
    virtual int state_size() const = 0;
    virtual int size_index() const = 0;  // index of w in the state; h follows
    virtual cv::Mat transition(double dt) const = 0;  // CV_64F, state_size() square
};
std::unique_ptr<const KalmanModel> make_kalman_model(const Params& params);

// kalman_anchor: which point of a box the state's x, y is.
class KalmanAnchor {
public:
    virtual ~KalmanAnchor() = default;
    virtual const char* name() const = 0;
    virtual cv::Point2d position(const Box& box) const = 0;
    virtual Box box(double x, double y, double w, double h) const = 0;  // the box whose anchor is (x, y)
};
std::unique_ptr<const KalmanAnchor> make_kalman_anchor(const Params& params);

// assign_to: the box of a track that observations are matched against.
class AssignmentReference {
public:
    virtual ~AssignmentReference() = default;
    virtual const char* name() const = 0;
    virtual Box box(const TrackBank& bank, const Track& track) const = 0;
};
std::unique_ptr<const AssignmentReference> make_assignment_reference(const Params& params);

// cost[r][c]: track r against observation c.
using CostMatrix = std::vector<std::vector<double>>;
// What the assignment decided for an observation: it corrects a track, starts one, or is
// dropped (only with new_tracks = outside_gate).
enum class Fate : char { StartsTrack, Used, Unused };
struct Matching {
    std::vector<int> observation_of_track;  // per track: the observation that corrects it, or -1
    std::vector<Fate> fate;                 // per observation
};

// new_tracks: which pairs are matched (never one costing >= max_cost) and which observations
// start tracks. A pure function of the costs.
class AssignmentPolicy {
public:
    virtual ~AssignmentPolicy() = default;
    virtual const char* name() const = 0;
    virtual Matching match(const CostMatrix& cost, std::size_t observations, double max_cost) const = 0;
};
std::unique_ptr<const AssignmentPolicy> make_assignment_policy(const Params& params);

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
    // Matches observations to tracks, corrects the matched ones and counts the misses;
    // returns each observation's fate.
    std::vector<Fate> assign(const std::vector<Observation>& observations);
    static cv::Point2d integer_centre(const Box& b);  // x + w/2, y + h/2 in integers (cv::Rect's)
    void delete_stale();  // tracks unmatched for more than track_timeout_frames
    void warp_and_predict(Track& track, const cv::Matx33d& prev_to_t, double dt) const;
    CostMatrix costs(const std::vector<Observation>& observations) const;
    Track make_track(const Box& box);
    cv::Mat measurement(const Box& box) const;

    const Params& params_;
    int window_;
    std::unique_ptr<const KalmanModel> model_;
    std::unique_ptr<const KalmanAnchor> anchor_;
    std::unique_ptr<const AssignmentReference> reference_;
    std::unique_ptr<const AssignmentPolicy> policy_;
    int next_id_ = 1;
    cv::Size frame_;  // the motion image's size, for integer_geometry's clamping
    std::vector<Track> tracks_;
};

}  // namespace refdet
