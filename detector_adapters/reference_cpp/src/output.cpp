#include "output.hpp"

#include <cmath>
#include <cstdio>

namespace refdet {
namespace {

std::string number(double v, const char* format) {
    if (!std::isfinite(v)) return "null";
    char buf[64];
    std::snprintf(buf, sizeof buf, format, v);
    std::string s(buf);
    return s == "-0.00" || s == "-0.000" || s == "-0.0000" ? s.substr(1) : s;
}

std::string optional_number(const std::optional<double>& v, const char* format) {
    return v ? number(*v, format) : "null";
}

std::string quoted(const std::string& text) {
    std::string out = "\"";
    for (const char c : text) {
        if (c == '"' || c == '\\') out += '\\';
        if (static_cast<unsigned char>(c) < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", c);
            out += buf;
            continue;
        }
        out += c;
    }
    return out + "\"";
}

std::string track_json(const TrackReport& t) {
    std::string s = "{\"id\": " + std::to_string(t.id);
    s += ", \"box\": [" + number(t.box.x0, "%.2f") + ", " + number(t.box.y0, "%.2f") + ", " +
         number(t.box.x1, "%.2f") + ", " + number(t.box.y1, "%.2f") + "]";
    s += ", \"score\": " + number(t.score, "%.4f");
    s += std::string(", \"periodic\": ") + (t.periodic ? "true" : "false");
    s += ", \"frequency_hz\": " + optional_number(t.frequency_hz, "%.4f");
    s += ", \"frequency_kind\": \"signal\"";
    const std::optional<double> rate =
        t.frequency_hz ? std::optional<double>(*t.frequency_hz / 2) : std::nullopt;
    s += ", \"gesture_rate_hz\": " + optional_number(rate, "%.4f");
    s += ", \"p_value\": " + optional_number(t.p_value, "%.4e");
    s += ", \"displacement_px\": " + optional_number(t.displacement_px, "%.2f");
    s += std::string(", \"stationary\": ") + (t.stationary ? "true" : "false");
    if (t.symmetry) s += ", \"symmetry\": " + number(*t.symmetry, "%.3f");
    if (t.upper_fraction) s += ", \"upper_fraction\": " + number(*t.upper_fraction, "%.3f");
    if (t.rejected) s += ", \"rejected\": " + (t.rejected->empty() ? std::string("null") : quoted(*t.rejected));
    return s + "}";
}

std::string matrix_json(const cv::Matx33d& m) {
    std::string s = "[";
    for (int i = 0; i < 9; ++i) s += (i ? ", " : "") + number(m.val[i], "%.9g");
    return s + "]";
}

std::string timings_json(const StageTimes& t) {
    return "{\"preprocess\": " + number(t.preprocess, "%.3f") + ", \"features\": " + number(t.features, "%.3f") +
           ", \"homography\": " + number(t.homography, "%.3f") + ", \"motion_image\": " +
           number(t.motion_image, "%.3f") + ", \"salient\": " + number(t.salient, "%.3f") +
           ", \"tracking\": " + number(t.tracking, "%.3f") + ", \"periodicity\": " +
           number(t.periodicity, "%.3f") + ", \"total\": " + number(t.total, "%.3f") + "}";
}

}  // namespace

std::string format_frame_line(int frame, const FrameResult& result, bool with_timings) {
    std::string s = "{\"frame\": " + std::to_string(frame) + ", \"tracks\": [";
    for (size_t i = 0; i < result.tracks.size(); ++i) s += (i ? ", " : "") + track_json(result.tracks[i]);
    s += "]";
    if (!result.skipped.empty()) s += ", \"skipped\": " + quoted(result.skipped);
    if (result.t_to_prev) s += ", \"t_to_prev\": " + matrix_json(*result.t_to_prev);
    if (result.clusters) s += ", \"clusters\": " + std::to_string(*result.clusters);
    if (result.boxes_kept) s += ", \"boxes_kept\": " + std::to_string(*result.boxes_kept);
    if (with_timings) s += ", \"timings_ms\": " + timings_json(result.times);
    return s + "}";
}

std::string format_skipped_line(int frame, const std::string& reason) {
    return "{\"frame\": " + std::to_string(frame) + ", \"tracks\": [], \"skipped\": " + quoted(reason) + "}";
}

}  // namespace refdet
