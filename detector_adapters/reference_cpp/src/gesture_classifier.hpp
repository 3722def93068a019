// Stages 7-8: per track, periodicity of the mean-motion signal over the last N frames and
// the camera-independent displacement over the same window (Eqs. 2-3).
#pragma once
#include <optional>
#include <string>
#include <unordered_map>

#include "geometry.hpp"
#include "params.hpp"
#include "periodicity.hpp"
#include "track_bank.hpp"

namespace refdet {

struct TrackReport {
    int id = 0;
    Box box;                              // frame t pixels
    bool periodic = false;                // significant and in band
    std::optional<double> frequency_hz;   // dominant frequency of the motion signal
    std::optional<double> p_value;
    std::optional<double> displacement_px;
    bool stationary = false;
    double score = 0;                     // 1 - p when in band, else 0
    std::optional<double> symmetry;       // left/right correlation (symmetry_test)
    std::optional<double> upper_fraction; // share of the box's motion in its upper half (upper_motion_test)
    int signal_run = 0;                   // consecutive frames passing every other test (signal_min_frames > 0)
    std::optional<std::string> rejected;  // report_rejections: the first test it failed; "": the signal
};

// What the platform facts say about the frame being classified (empty: nothing).
struct FrameFacts {
    std::optional<double> altitude_m;
    std::optional<double> pitch_deg;  // gimbal pitch, negative looking down
};

class GestureClassifier {
public:
    GestureClassifier(const Params& params, double fps, int window, bool reference_path);
    // `ring` holds T_i^{i-1} up to the current frame t. Decisions need a full window of N
    // samples (frames t-N+1..t); the displacement compares the current centre mapped into
    // frame t-N+1 by T_t^{t-N+1} (Eq. 2, N-1 factors) with the centre N-1 frames ago.
    TrackReport classify(const Track& track, const Box& box, const HomographyRing& ring,
                         const FrameFacts& facts = {});
    // Call once per processed frame before its tracks are classified: signal_min_frames
    // counts consecutive processed frames per track id.
    void begin_frame();

private:
    bool in_band(double f) const;
    // The displacement threshold: max_displacement_px, grown by the parallax allowance.
    double displacement_limit(const Track& track, const HomographyRing& ring, const FrameFacts& facts) const;
    static std::string rejection(const TrackReport& r, bool band, double limit, const Params& p, int n, int window,
                                 bool judged_stationary_periodic);
    const Params& params_;
    double fps_;
    int window_;
    PeriodicityAnalyser analyser_;
    std::unordered_map<int, int> runs_, previous_runs_;  // track id -> signal_run (signal_min_frames)
};

}  // namespace refdet
