#include "gesture_classifier.hpp"

#include <cmath>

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

}  // namespace

GestureClassifier::GestureClassifier(const Params& params, double fps, int window, bool reference_path)
    : params_(params), fps_(fps), window_(window), analyser_(options_from(params, reference_path)) {}

bool GestureClassifier::in_band(double f) const {
    return f >= params_.band_min_hz && (params_.band_max_inclusive ? f <= params_.band_max_hz : f < params_.band_max_hz);
}

TrackReport GestureClassifier::classify(const Track& track, const Box& box, const HomographyRing& ring) {
    TrackReport r;
    r.id = track.id;
    r.box = box;
    if (static_cast<int>(track.signal.size()) < window_) return r;

    const std::vector<double> signal(track.signal.begin(), track.signal.end());
    const PeriodicityResult p = analyser_.analyse(signal, fps_);
    r.frequency_hz = p.frequency_hz;
    r.p_value = p.p_value;
    const bool band = in_band(p.frequency_hz);
    r.periodic = band && p.p_value < params_.significance_alpha;
    r.score = band ? 1.0 - p.p_value : 0.0;

    const cv::Point2d moved = apply_homography(ring.chain(window_ - 1), track.centres.back());
    const cv::Point2d d = moved - track.centres.front();
    r.displacement_px = std::sqrt(d.x * d.x + d.y * d.y);
    r.stationary = !params_.stationarity_test || *r.displacement_px < params_.max_displacement_px;
    return r;
}

}  // namespace refdet
