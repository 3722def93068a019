#include "gesture_classifier.hpp"

#include <cmath>
#include <cstdio>

namespace refdet {
namespace {

PeriodicityOptions options_from(const Params& p, bool reference_path) {
    PeriodicityOptions o;
    o.detrend = p.detrend == "linear" ? Detrend::Linear : Detrend::Mean;
    o.spectrum = p.spectrum == "power" ? Spectrum::Power : Spectrum::Magnitude;
    o.test = p.significance_test == "fisher" ? SignificanceTest::Fisher : SignificanceTest::ExpApprox;
    o.cache_twiddles = !reference_path;
    return o;
}

// Pearson correlation of two equally long series; 0 when either is constant.
double correlation(const std::deque<double>& a, const std::deque<double>& b) {
    const size_t n = std::min(a.size(), b.size());
    if (n < 2) return 0;
    double ma = 0, mb = 0;
    for (size_t i = 0; i < n; ++i) { ma += a[a.size() - n + i]; mb += b[b.size() - n + i]; }
    ma /= n;
    mb /= n;
    double sab = 0, saa = 0, sbb = 0;
    for (size_t i = 0; i < n; ++i) {
        const double x = a[a.size() - n + i] - ma, y = b[b.size() - n + i] - mb;
        sab += x * y;
        saa += x * x;
        sbb += y * y;
    }
    return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : 0.0;
}

std::string format(const char* pattern, double a, double b = 0, double c = 0) {
    char buf[160];
    std::snprintf(buf, sizeof buf, pattern, a, b, c);
    return buf;
}

}  // namespace

GestureClassifier::GestureClassifier(const Params& params, double fps, int window, bool reference_path)
    : params_(params), fps_(fps), window_(window), analyser_(options_from(params, reference_path)) {}

bool GestureClassifier::in_band(double f) const {
    return f >= params_.band_min_hz && (params_.band_max_inclusive ? f <= params_.band_max_hz : f < params_.band_max_hz);
}

double GestureClassifier::displacement_limit(const Track& track, const HomographyRing& ring,
                                             const FrameFacts& facts) const {
    const double h = params_.parallax_height_m;
    if (h <= 0 || !facts.altitude_m || *facts.altitude_m <= h + 0.5) return params_.max_displacement_px;
    // A point h above the ground seen from altitude A shifts against the ground by h / (A - h)
    // of the camera's travel; the travel at the track is how far the ground motion over the
    // window moves its centre.
    const cv::Point2d now = track.centres.back();
    const cv::Point2d d = apply_homography(ring.chain(window_ - 1), now) - now;
    return params_.max_displacement_px + std::sqrt(d.x * d.x + d.y * d.y) * h / (*facts.altitude_m - h);
}

std::string GestureClassifier::rejection(const TrackReport& r, bool band, double limit, const Params& p, int n,
                                         int window, bool judged_stationary_periodic) {
    if (n < window) return format("window not full: %.0f of %.0f samples", n, window);
    if (!band) return format("signal frequency %.2f Hz outside [%.2f, %.2f] Hz", *r.frequency_hz, p.band_min_hz, p.band_max_hz);
    if (*r.p_value >= p.significance_alpha) return format("not significant: p %.2e >= %.2e", *r.p_value, p.significance_alpha);
    if (r.symmetry && *r.symmetry < p.symmetry_min_correlation)
        return format("not the signal: left/right motion correlation %.2f < %.2f (the arms do not move together)",
                      *r.symmetry, p.symmetry_min_correlation);
    if (r.upper_fraction && *r.upper_fraction < p.upper_motion_min_fraction)
        return format("not the signal: %.2f of the motion in the box's upper half < %.2f (no arms above a body)",
                      *r.upper_fraction, p.upper_motion_min_fraction);
    if (!r.stationary) return format("not stationary: displacement %.1f px >= %.1f px", *r.displacement_px, limit);
    if (judged_stationary_periodic && p.signal_min_frames > 0 && r.signal_run < p.signal_min_frames)
        return format("not yet the signal: periodic and stationary for %.0f of %.0f frames", r.signal_run,
                      p.signal_min_frames);
    return "";
}

void GestureClassifier::begin_frame() {
    if (params_.signal_min_frames <= 0) return;
    previous_runs_.swap(runs_);
    runs_.clear();
}

TrackReport GestureClassifier::classify(const Track& track, const Box& box, const HomographyRing& ring,
                                        const FrameFacts& facts) {
    TrackReport r;
    r.id = track.id;
    r.box = box;
    const int samples = static_cast<int>(track.signal.size());
    if (samples < window_) {
        if (params_.report_rejections) r.rejected = rejection(r, false, 0, params_, samples, window_, false);
        return r;
    }

    const std::vector<double> signal(track.signal.begin(), track.signal.end());
    const PeriodicityResult p = analyser_.analyse(signal, fps_);
    r.frequency_hz = p.frequency_hz;
    r.p_value = p.p_value;
    const bool band = in_band(p.frequency_hz);
    r.periodic = band && p.p_value < params_.significance_alpha;
    r.score = band ? 1.0 - p.p_value : 0.0;
    const bool level_view = !facts.pitch_deg || -*facts.pitch_deg <= params_.symmetry_max_depression_deg;
    if (params_.symmetry_test && level_view) {
        r.symmetry = correlation(track.left, track.right);
        if (*r.symmetry < params_.symmetry_min_correlation) r.periodic = false;  // periodic, not the signal
    }
    const double depression = facts.pitch_deg ? -*facts.pitch_deg : 0.0;
    if (params_.upper_motion_test && facts.altitude_m && depression >= params_.upper_motion_min_depression_deg) {
        double up = 0, low = 0;
        for (const double v : track.upper) up += v;
        for (const double v : track.lower) low += v;
        r.upper_fraction = up + low > 0 ? up / (up + low) : 0.5;
        if (*r.upper_fraction < params_.upper_motion_min_fraction) r.periodic = false;  // periodic, not the signal
    }
    const cv::Point2d moved = apply_homography(ring.chain(window_ - 1), track.centres.back());
    const cv::Point2d d = moved - track.centres.front();
    r.displacement_px = std::sqrt(d.x * d.x + d.y * d.y);
    const double limit = displacement_limit(track, ring, facts);
    r.stationary = !params_.stationarity_test || *r.displacement_px < limit;
    const bool candidate = r.periodic && r.stationary;
    if (params_.signal_min_frames > 0) {
        const auto before = previous_runs_.find(track.id);
        r.signal_run = candidate ? (before == previous_runs_.end() ? 0 : before->second) + 1 : 0;
        runs_[track.id] = r.signal_run;
        if (candidate && r.signal_run < params_.signal_min_frames) r.periodic = false;  // not yet the signal
    }
    if (params_.report_rejections) r.rejected = rejection(r, band, limit, params_, samples, window_, candidate);
    return r;
}

}  // namespace refdet
