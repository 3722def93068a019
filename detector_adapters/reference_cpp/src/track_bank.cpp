#include "track_bank.hpp"

#include <algorithm>
#include <cmath>

#include "hungarian.hpp"

namespace refdet {
namespace {

// Transition over dt: position += v dt (+ a dt^2 / 2 with acceleration), v += a dt; size constant.
cv::Mat constant_velocity_transition(int state_size, double dt) {
    cv::Mat f = cv::Mat::eye(state_size, state_size, CV_64F);
    f.at<double>(0, 2) = dt;
    f.at<double>(1, 3) = dt;
    return f;
}

// acceleration (paper): x y vx vy ax ay w h.
class AccelerationModel final : public KalmanModel {
public:
    const char* name() const override { return "acceleration"; }
    int state_size() const override { return 8; }
    int size_index() const override { return 6; }
    cv::Mat transition(double dt) const override {
        cv::Mat f = constant_velocity_transition(8, dt);
        f.at<double>(0, 4) = dt * dt / 2;
        f.at<double>(1, 5) = dt * dt / 2;
        f.at<double>(2, 4) = dt;
        f.at<double>(3, 5) = dt;
        return f;
    }
};

// velocity (library): x y vx vy w h.
class VelocityModel final : public KalmanModel {
public:
    const char* name() const override { return "velocity"; }
    int state_size() const override { return 6; }
    int size_index() const override { return 4; }
    cv::Mat transition(double dt) const override { return constant_velocity_transition(6, dt); }
};

// centre (paper, reading: a cluster's position).
class CentreAnchor final : public KalmanAnchor {
public:
    const char* name() const override { return "centre"; }
    cv::Point2d position(const Box& b) const override { return b.centre(); }
    Box box(double x, double y, double w, double h) const override {
        return {x - w / 2, y - h / 2, x + w / 2, y + h / 2};
    }
};

// top_left (library).
class TopLeftAnchor final : public KalmanAnchor {
public:
    const char* name() const override { return "top_left"; }
    cv::Point2d position(const Box& b) const override { return {b.x0, b.y0}; }
    Box box(double x, double y, double w, double h) const override { return {x, y, x + w, y + h}; }
};

// prediction (paper, reading: the predicted state is associated): the box of the state now.
class PredictionReference final : public AssignmentReference {
public:
    const char* name() const override { return "prediction"; }
    Box box(const TrackBank& bank, const Track& track) const override { return bank.box_of(track); }
};

// last_box (library): the track's box after the previous frame, not moved by the camera.
class LastBoxReference final : public AssignmentReference {
public:
    const char* name() const override { return "last_box"; }
    Box box(const TrackBank&, const Track& track) const override { return track.last_box; }
};

constexpr double kBlocked = 1e9;  // a gated pair's cost: never preferred over a free row

// unmatched (paper, reading): the Hungarian assignment over all pairs, gated pairs blocked;
// every observation left unmatched starts a track.
class UnmatchedStartTracks final : public AssignmentPolicy {
public:
    const char* name() const override { return "unmatched"; }
    Matching match(const CostMatrix& cost, std::size_t observations, double max_cost) const override {
        CostMatrix gated = cost;
        for (auto& row : gated)
            for (auto& c : row)
                if (c >= max_cost) c = kBlocked;
        const std::vector<int> match = hungarian(gated);
        Matching m{std::vector<int>(cost.size(), -1), std::vector<Fate>(observations, Fate::StartsTrack)};
        for (size_t r = 0; r < cost.size(); ++r) {
            const int c = match[r];
            if (c < 0 || cost[r][c] >= max_cost) continue;
            m.observation_of_track[r] = c;
            m.fate[c] = Fate::Used;
        }
        return m;
    }
};

// outside_gate (library): with tracks present, only tracks and observations with a pair under
// the gate enter the assignment; an observation no track could match, or one paired at or
// above the gate, starts a track; the others go unused.
class OutsideGateStartTracks final : public AssignmentPolicy {
public:
    const char* name() const override { return "outside_gate"; }
    Matching match(const CostMatrix& cost, std::size_t observations, double max_cost) const override {
        Matching m{std::vector<int>(cost.size(), -1), std::vector<Fate>(observations, Fate::StartsTrack)};
        if (cost.empty()) return m;
        const std::vector<int> rows = gated_rows(cost, max_cost), cols = gated_cols(cost, observations, max_cost);
        for (const int c : cols) m.fate[c] = Fate::Unused;
        CostMatrix gated(rows.size(), std::vector<double>(cols.size()));
        for (size_t i = 0; i < rows.size(); ++i)
            for (size_t j = 0; j < cols.size(); ++j) {
                const double c = cost[rows[i]][cols[j]];
                gated[i][j] = c >= max_cost ? kBlocked : c;
            }
        const std::vector<int> match = hungarian(gated);
        for (size_t i = 0; i < rows.size(); ++i) {
            if (match[i] < 0) continue;
            const int r = rows[i], c = cols[match[i]];
            if (cost[r][c] < max_cost) {
                m.observation_of_track[r] = c;
                m.fate[c] = Fate::Used;
            } else {
                m.fate[c] = Fate::StartsTrack;  // paired above the gate: the library lets it start a track
            }
        }
        return m;
    }

private:
    // The tracks, and the observations, with at least one pair under the gate.
    static std::vector<int> gated_rows(const CostMatrix& cost, double max_cost) {
        std::vector<int> rows;
        for (size_t r = 0; r < cost.size(); ++r)
            if (std::any_of(cost[r].begin(), cost[r].end(), [max_cost](double c) { return c < max_cost; }))
                rows.push_back(static_cast<int>(r));
        return rows;
    }
    static std::vector<int> gated_cols(const CostMatrix& cost, std::size_t observations, double max_cost) {
        std::vector<int> cols;
        for (size_t c = 0; c < observations; ++c)
            if (std::any_of(cost.begin(), cost.end(), [c, max_cost](const auto& row) { return row[c] < max_cost; }))
                cols.push_back(static_cast<int>(c));
        return cols;
    }
};

}  // namespace

std::unique_ptr<const KalmanModel> make_kalman_model(const Params& params) {
    if (params.kalman_model == "acceleration") return std::make_unique<AccelerationModel>();
    if (params.kalman_model == "velocity") return std::make_unique<VelocityModel>();
    throw unknown_choice("kalman_model", params.kalman_model);
}

std::unique_ptr<const KalmanAnchor> make_kalman_anchor(const Params& params) {
    if (params.kalman_anchor == "centre") return std::make_unique<CentreAnchor>();
    if (params.kalman_anchor == "top_left") return std::make_unique<TopLeftAnchor>();
    throw unknown_choice("kalman_anchor", params.kalman_anchor);
}

std::unique_ptr<const AssignmentReference> make_assignment_reference(const Params& params) {
    if (params.assign_to == "prediction") return std::make_unique<PredictionReference>();
    if (params.assign_to == "last_box") return std::make_unique<LastBoxReference>();
    throw unknown_choice("assign_to", params.assign_to);
}

std::unique_ptr<const AssignmentPolicy> make_assignment_policy(const Params& params) {
    if (params.new_tracks == "unmatched") return std::make_unique<UnmatchedStartTracks>();
    if (params.new_tracks == "outside_gate") return std::make_unique<OutsideGateStartTracks>();
    throw unknown_choice("new_tracks", params.new_tracks);
}

TrackBank::TrackBank(const Params& params, int window)
    : params_(params),
      window_(window),
      model_(make_kalman_model(params)),
      anchor_(make_kalman_anchor(params)),
      reference_(make_assignment_reference(params)),
      policy_(make_assignment_policy(params)) {}

Box TrackBank::box_of(const Track& track) const {
    const cv::Mat& s = track.filter.statePost;
    const int size = model_->size_index();
    const Box anchored = anchor_->box(s.at<double>(0), s.at<double>(1), s.at<double>(size), s.at<double>(size + 1));
    if (!params_.integer_geometry) return anchored;
    // cv::Rect(x, y, w, h) of the state, each truncated, then clamped to the frame.
    const int xi = static_cast<int>(anchored.x0), yi = static_cast<int>(anchored.y0);
    const int wi = static_cast<int>(s.at<double>(size)), hi = static_cast<int>(s.at<double>(size + 1));
    const auto clamp_x = [this](int v) { return static_cast<double>(std::clamp(v, 0, frame_.width)); };
    const auto clamp_y = [this](int v) { return static_cast<double>(std::clamp(v, 0, frame_.height)); };
    return {clamp_x(xi), clamp_y(yi), clamp_x(xi + wi), clamp_y(yi + hi)};
}

cv::Mat TrackBank::measurement(const Box& b) const {
    const cv::Point2d a = anchor_->position(b);
    return (cv::Mat_<double>(4, 1) << a.x, a.y, b.width(), b.height());
}

Track TrackBank::make_track(const Box& box) {
    const int n = model_->state_size(), size = model_->size_index();
    Track t;
    t.id = next_id_++;
    t.filter.init(n, 4, 0, CV_64F);
    t.filter.measurementMatrix = cv::Mat::zeros(4, n, CV_64F);
    t.filter.measurementMatrix.at<double>(0, 0) = 1;
    t.filter.measurementMatrix.at<double>(1, 1) = 1;
    t.filter.measurementMatrix.at<double>(2, size) = 1;
    t.filter.measurementMatrix.at<double>(3, size + 1) = 1;
    t.filter.processNoiseCov = cv::Mat::eye(n, n, CV_64F) * params_.kalman_process_noise;
    t.filter.measurementNoiseCov = cv::Mat::eye(4, 4, CV_64F) * params_.kalman_measurement_noise;
    t.filter.errorCovPost = cv::Mat::eye(n, n, CV_64F) * params_.kalman_initial_covariance;
    const cv::Mat z = measurement(box);
    t.filter.statePost = cv::Mat::zeros(n, 1, CV_64F);
    t.filter.statePost.at<double>(0) = z.at<double>(0);
    t.filter.statePost.at<double>(1) = z.at<double>(1);
    t.filter.statePost.at<double>(size) = z.at<double>(2);
    t.filter.statePost.at<double>(size + 1) = z.at<double>(3);
    t.last_box = box;
    return t;
}

void TrackBank::warp_and_predict(Track& track, const cv::Matx33d& prev_to_t, double dt) const {
    cv::Mat& s = track.filter.statePost;
    const cv::Point2d p(s.at<double>(0), s.at<double>(1));
    const cv::Point2d v(s.at<double>(2), s.at<double>(3));
    const cv::Point2d p_t = apply_homography(prev_to_t, p);
    s.at<double>(0) = p_t.x;
    s.at<double>(1) = p_t.y;
    if (params_.kalman_warp_velocity) {
        const cv::Point2d ahead = apply_homography(prev_to_t, p + v * dt);
        s.at<double>(2) = (ahead.x - p_t.x) / dt;
        s.at<double>(3) = (ahead.y - p_t.y) / dt;
    }
    track.filter.transitionMatrix = model_->transition(dt);
    track.filter.predict();
}

CostMatrix TrackBank::costs(const std::vector<Observation>& observations) const {
    CostMatrix cost(tracks_.size(), std::vector<double>(observations.size()));
    for (size_t r = 0; r < tracks_.size(); ++r) {
        const Box reference = reference_->box(*this, tracks_[r]);
        for (size_t c = 0; c < observations.size(); ++c) {
            const cv::Point2d d = params_.integer_geometry
                                      ? integer_centre(reference) - integer_centre(observations[c].box)
                                      : reference.centre() - observations[c].box.centre();
            double value = params_.assign_cost_offset + std::sqrt(d.x * d.x + d.y * d.y);
            if (params_.assign_cost_integer) value = std::floor(value);
            cost[r][c] = value;
        }
    }
    return cost;
}

cv::Point2d TrackBank::integer_centre(const Box& b) {
    const int x = static_cast<int>(b.x0), y = static_cast<int>(b.y0);
    return {static_cast<double>(x + static_cast<int>(b.width()) / 2), static_cast<double>(y + static_cast<int>(b.height()) / 2)};
}

std::vector<Fate> TrackBank::assign(const std::vector<Observation>& observations) {
    Matching m = policy_->match(costs(observations), observations.size(), params_.assign_max_cost);
    for (size_t r = 0; r < tracks_.size(); ++r) {
        const int c = m.observation_of_track[r];
        if (c < 0) {
            ++tracks_[r].misses;
            continue;
        }
        tracks_[r].filter.correct(measurement(observations[c].box));
        tracks_[r].misses = 0;
    }
    return std::move(m.fate);
}

void TrackBank::delete_stale() {
    std::vector<Track> kept;
    for (auto& track : tracks_)
        if (track.misses <= params_.track_timeout_frames) kept.push_back(std::move(track));
    tracks_ = std::move(kept);
}

void TrackBank::update(const std::vector<Observation>& observations, const cv::Matx33d& t_to_prev,
                       double dt, const MotionImage& d) {
    frame_ = d.frame_size();
    const cv::Matx33d prev_to_t = t_to_prev.inv();
    for (auto& track : tracks_) warp_and_predict(track, prev_to_t, dt);
    const std::vector<Fate> fate = assign(observations);
    if (params_.timeout_every_frame || !observations.empty()) delete_stale();
    for (size_t c = 0; c < observations.size(); ++c)
        if (fate[c] == Fate::StartsTrack) tracks_.push_back(make_track(observations[c].box));

    for (auto& track : tracks_) {
        const Box box = box_of(track);
        track.last_box = box;
        const Box read = params_.integer_geometry ? box : apply_homography(t_to_prev, box);
        track.signal.push_back(d.mean_in(read));
        track.centres.push_back(box.centre());
        while (static_cast<int>(track.signal.size()) > window_) track.signal.pop_front();
        while (static_cast<int>(track.centres.size()) > window_) track.centres.pop_front();
        if (params_.symmetry_test) {
            const double mid = (read.x0 + read.x1) / 2;
            track.left.push_back(d.mean_in(Box{read.x0, read.y0, mid, read.y1}));
            track.right.push_back(d.mean_in(Box{mid, read.y0, read.x1, read.y1}));
            while (static_cast<int>(track.left.size()) > window_) track.left.pop_front();
            while (static_cast<int>(track.right.size()) > window_) track.right.pop_front();
        }
        if (params_.upper_motion_test) {
            const double mid = (read.y0 + read.y1) / 2;
            track.upper.push_back(d.mean_in(Box{read.x0, read.y0, read.x1, mid}));
            track.lower.push_back(d.mean_in(Box{read.x0, mid, read.x1, read.y1}));
            while (static_cast<int>(track.upper.size()) > window_) track.upper.pop_front();
            while (static_cast<int>(track.lower.size()) > window_) track.lower.pop_front();
        }
    }
}

}  // namespace refdet
