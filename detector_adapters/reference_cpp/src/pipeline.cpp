#include "pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace refdet {
namespace {

// Stage times: wall-clock (steady) or this thread's CPU time (stable on a loaded machine).
class StageClock {
public:
    explicit StageClock(Clock kind) : kind_(kind), last_(now()) {}
    // Milliseconds since the previous lap (or construction).
    double lap() {
        const double t = now();
        const double ms = t - last_;
        last_ = t;
        return ms;
    }

private:
    double now() const {
        if (kind_ == Clock::ThreadCpu) {
            timespec ts{};
            clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
            return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
        }
        return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
    }
    Clock kind_;
    double last_;
};

// N: a fixed frame count (history_frames, the library) or window_seconds at this fps (the paper).
int window_for(const Params& p, double fps) {
    if (p.history_frames > 0) return p.history_frames;
    return std::max(8, static_cast<int>(std::lround(p.window_seconds * fps)));
}

}  // namespace

double kalman_step_seconds(const Params& p, double fps, int frames) {
    const double per_frame = p.kalman_frame_seconds > 0 ? p.kalman_frame_seconds : 1.0 / fps;
    if (p.kalman_skipped_frame_seconds < 0) return frames * per_frame;
    // The library's wall clock: a frame whose motion estimate failed costs it far less than a
    // processed one.
    return per_frame + (frames - 1) * p.kalman_skipped_frame_seconds;
}

Pipeline::Pipeline(const Params& params, double fps, PathOptions path)
    : params_(params),
      path_(path),
      fps_(fps),
      window_(window_for(params_, fps)),
      features_(params_, !path.reference),
      ego_motion_(params_),
      motion_image_(params_, !path.reference),
      salient_(params_, path.reference),
      tracks_(params_, window_),
      classifier_(params_, fps, window_, path.reference),
      ring_(window_) {}

void Pipeline::reset_history() {
    tracks_.clear();
    ring_.clear();
    motion_image_.reset();
    tracked_index_.reset();
}

FrameResult Pipeline::process(const cv::Mat& bgr, int index) {
    FrameResult out;
    StageClock clock(path_.clock);
    cv::Mat grey;
    if (bgr.channels() == 1) grey = bgr.clone();
    else cv::cvtColor(bgr, grey, bgr.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
    out.times.preprocess = clock.lap();

    const FeatureMatches matches = features_.track(grey);
    out.times.features = clock.lap();

    const bool first = !prev_index_.has_value();
    cv::Mat prev_grey = prev_grey_;
    prev_grey_ = grey;
    prev_index_ = index;
    if (first) {
        out.times.total = out.times.preprocess + out.times.features;
        return out;
    }

    std::string failure;
    std::vector<Box> movers;  // frame t-1 pixels: the tracks' boxes after the last update
    if (params_.homography_exclude_tracks)
        for (const auto& track : tracks_.tracks()) movers.push_back(track.last_box);
    const std::optional<EgoMotion> motion = ego_motion_.estimate(matches, grey.size(), failure, movers);
    out.times.homography = clock.lap();
    if (!motion) {
        // The rest of the pipeline does not run for this frame. Without a reset, the next
        // frame's T (to this frame) stands for the motion since the last processed frame,
        // i.e. this frame's own motion counts as the identity.
        if (params_.failure_resets_tracks) reset_history();
        out.skipped = failure;
        out.times.total = out.times.preprocess + out.times.features + out.times.homography;
        return out;
    }
    ring_.push(motion->t_to_prev);
    if (params_.report_homography) out.t_to_prev = motion->t_to_prev;

    motion_image_.update(grey, prev_grey, motion->t_to_prev);
    out.times.motion_image = clock.lap();

    std::optional<double> eps_px;
    if (params_.dbscan_eps_metres > 0) {
        if (const auto depth = platform_.ground_depth_at_centre(index))
            eps_px = (*platform_.K)(0, 0) * params_.dbscan_eps_metres / *depth;
    }
    int clusters = 0;
    const std::vector<Observation> observations =
        salient_.detect(matches, *motion, motion_image_, grey.size(), eps_px, &clusters);
    if (params_.report_clusters) {
        out.clusters = clusters;
        out.boxes_kept = static_cast<int>(observations.size());
    }
    out.times.salient = clock.lap();

    // The tracks move by the time since they were last updated (skipped frames included).
    const double dt = tracked_index_ ? kalman_step_seconds(params_, fps_, index - *tracked_index_) : 0.0;
    tracks_.update(observations, motion->t_to_prev, dt, motion_image_);
    tracked_index_ = index;
    out.times.tracking = clock.lap();

    FrameFacts facts;
    double altitude = 0, pitch = 0;
    if (platform_.telemetry_at(index, altitude, pitch)) {
        facts.altitude_m = altitude;
        facts.pitch_deg = pitch;
    }
    classifier_.begin_frame();
    for (const auto& track : tracks_.tracks())
        out.tracks.push_back(classifier_.classify(track, tracks_.box_of(track), ring_, facts));
    std::sort(out.tracks.begin(), out.tracks.end(),
              [](const TrackReport& a, const TrackReport& b) { return a.id < b.id; });
    out.times.periodicity = clock.lap();

    const StageTimes& t = out.times;
    out.times.total = t.preprocess + t.features + t.homography + t.motion_image + t.salient + t.tracking + t.periodicity;
    return out;
}

}  // namespace refdet
