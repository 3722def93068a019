#include "track_bank.hpp"

#include <algorithm>
#include <cmath>

#include "hungarian.hpp"

namespace refdet {

TrackBank::TrackBank(const Params& params, int window)
    : params_(params),
      window_(window),
      acceleration_(params.kalman_model == "acceleration"),
      state_size_(acceleration_ ? 8 : 6),
      size_index_(acceleration_ ? 6 : 4) {}

cv::Point2d TrackBank::anchor_of(const Box& b) const {
    return params_.kalman_anchor == "centre" ? b.centre() : cv::Point2d(b.x0, b.y0);
}

Box TrackBank::box_of(const Track& track) const {
    const cv::Mat& s = track.filter.statePost;
    const double x = s.at<double>(0), y = s.at<double>(1);
    const double w = s.at<double>(size_index_), h = s.at<double>(size_index_ + 1);
    if (params_.integer_geometry) {
        // cv::Rect(x, y, w, h) of the state, each truncated, then clamped to the frame.
        const cv::Point2d a = params_.kalman_anchor == "centre" ? cv::Point2d(x - w / 2, y - h / 2) : cv::Point2d(x, y);
        const int xi = static_cast<int>(a.x), yi = static_cast<int>(a.y);
        const int wi = static_cast<int>(w), hi = static_cast<int>(h);
        const auto clamp_x = [this](int v) { return static_cast<double>(std::clamp(v, 0, frame_.width)); };
        const auto clamp_y = [this](int v) { return static_cast<double>(std::clamp(v, 0, frame_.height)); };
        return {clamp_x(xi), clamp_y(yi), clamp_x(xi + wi), clamp_y(yi + hi)};
    }
    if (params_.kalman_anchor == "centre") return {x - w / 2, y - h / 2, x + w / 2, y + h / 2};
    return {x, y, x + w, y + h};
}

cv::Mat TrackBank::measurement(const Box& b) const {
    const cv::Point2d a = anchor_of(b);
    return (cv::Mat_<double>(4, 1) << a.x, a.y, b.width(), b.height());
}

Track TrackBank::make_track(const Box& box) {
    Track t;
    t.id = next_id_++;
    t.filter.init(state_size_, 4, 0, CV_64F);
    t.filter.measurementMatrix = cv::Mat::zeros(4, state_size_, CV_64F);
    t.filter.measurementMatrix.at<double>(0, 0) = 1;
    t.filter.measurementMatrix.at<double>(1, 1) = 1;
    t.filter.measurementMatrix.at<double>(2, size_index_) = 1;
    t.filter.measurementMatrix.at<double>(3, size_index_ + 1) = 1;
    t.filter.processNoiseCov = cv::Mat::eye(state_size_, state_size_, CV_64F) * params_.kalman_process_noise;
    t.filter.measurementNoiseCov = cv::Mat::eye(4, 4, CV_64F) * params_.kalman_measurement_noise;
    t.filter.errorCovPost = cv::Mat::eye(state_size_, state_size_, CV_64F) * params_.kalman_initial_covariance;
    const cv::Mat z = measurement(box);
    t.filter.statePost = cv::Mat::zeros(state_size_, 1, CV_64F);
    t.filter.statePost.at<double>(0) = z.at<double>(0);
    t.filter.statePost.at<double>(1) = z.at<double>(1);
    t.filter.statePost.at<double>(size_index_) = z.at<double>(2);
    t.filter.statePost.at<double>(size_index_ + 1) = z.at<double>(3);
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
    // Transition over dt: position += v dt (+ a dt^2 / 2), v += a dt; size constant.
    cv::Mat f = cv::Mat::eye(state_size_, state_size_, CV_64F);
    f.at<double>(0, 2) = dt;
    f.at<double>(1, 3) = dt;
    if (acceleration_) {
        f.at<double>(0, 4) = dt * dt / 2;
        f.at<double>(1, 5) = dt * dt / 2;
        f.at<double>(2, 4) = dt;
        f.at<double>(3, 5) = dt;
    }
    track.filter.transitionMatrix = f;
    track.filter.predict();
}

std::vector<std::vector<double>> TrackBank::costs(const std::vector<Observation>& observations) const {
    std::vector<std::vector<double>> cost(tracks_.size(), std::vector<double>(observations.size()));
    for (size_t r = 0; r < tracks_.size(); ++r) {
        const Box reference = params_.assign_to == "prediction" ? box_of(tracks_[r]) : tracks_[r].last_box;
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

std::vector<char> TrackBank::assign_outside_gate(const std::vector<Observation>& observations) {
    std::vector<char> fate(observations.size(), kStartsTrack);
    if (tracks_.empty()) return fate;
    const auto cost = costs(observations);
    // Candidates: tracks and observations with at least one pair under the gate; only they
    // enter the assignment. An observation no track could match starts a track.
    std::vector<int> rows, cols;
    for (size_t r = 0; r < tracks_.size(); ++r)
        for (size_t c = 0; c < observations.size(); ++c)
            if (cost[r][c] < params_.assign_max_cost) {
                rows.push_back(static_cast<int>(r));
                break;
            }
    for (size_t c = 0; c < observations.size(); ++c)
        for (size_t r = 0; r < tracks_.size(); ++r)
            if (cost[r][c] < params_.assign_max_cost) {
                cols.push_back(static_cast<int>(c));
                fate[c] = kUnused;
                break;
            }
    const double blocked = 1e9;
    std::vector<std::vector<double>> gated(rows.size(), std::vector<double>(cols.size()));
    for (size_t i = 0; i < rows.size(); ++i)
        for (size_t j = 0; j < cols.size(); ++j) {
            const double c = cost[rows[i]][cols[j]];
            gated[i][j] = c >= params_.assign_max_cost ? blocked : c;
        }
    const std::vector<int> match = hungarian(gated);
    std::vector<char> matched(tracks_.size(), 0);
    for (size_t i = 0; i < rows.size(); ++i) {
        if (match[i] < 0) continue;
        const int r = rows[i], c = cols[match[i]];
        if (cost[r][c] < params_.assign_max_cost) {
            tracks_[r].filter.correct(measurement(observations[c].box));
            matched[r] = 1;
            fate[c] = kUsed;
        } else {
            fate[c] = kStartsTrack;  // paired above the gate: the library lets it start a track
        }
    }
    for (size_t r = 0; r < tracks_.size(); ++r) tracks_[r].misses = matched[r] ? 0 : tracks_[r].misses + 1;
    return fate;
}

std::vector<char> TrackBank::assign(const std::vector<Observation>& observations) {
    if (params_.new_tracks == "outside_gate") return assign_outside_gate(observations);
    const auto cost = costs(observations);
    std::vector<std::vector<double>> gated = cost;
    const double blocked = 1e9;  // pairs at or above the gate: never preferred over free rows
    for (auto& row : gated)
        for (auto& c : row)
            if (c >= params_.assign_max_cost) c = blocked;
    const std::vector<int> match = hungarian(gated);

    std::vector<char> observation_used(observations.size(), kStartsTrack);
    for (size_t r = 0; r < tracks_.size(); ++r) {
        const int c = match[r];
        if (c >= 0 && cost[r][c] < params_.assign_max_cost) {
            tracks_[r].filter.correct(measurement(observations[c].box));
            tracks_[r].misses = 0;
            observation_used[c] = kUsed;
        } else {
            ++tracks_[r].misses;
        }
    }
    return observation_used;
}

void TrackBank::delete_stale() {
    std::vector<Track> kept;
    for (auto& track : tracks_)
        if (track.misses <= params_.track_timeout_frames) kept.push_back(std::move(track));
    tracks_ = std::move(kept);
}

void TrackBank::update(const std::vector<Observation>& observations, const cv::Matx33d& t_to_prev,
                       double dt, const MotionImage& d) {
    frame_ = d.image().size();
    const cv::Matx33d prev_to_t = t_to_prev.inv();
    for (auto& track : tracks_) warp_and_predict(track, prev_to_t, dt);
    const std::vector<char> fate = assign(observations);
    if (params_.timeout_every_frame || !observations.empty()) delete_stale();
    for (size_t c = 0; c < observations.size(); ++c)
        if (fate[c] == kStartsTrack) tracks_.push_back(make_track(observations[c].box));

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
