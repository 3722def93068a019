#include "params.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "presets_embedded.hpp"

namespace refdet {
namespace {

string location(const string& origin, int line) {
    return line > 0 ? origin + ":" + std::to_string(line) : origin;
}

[[noreturn]] void fail(const string& origin, int line, const string& key, const string& msg) {
    throw ConfigError(location(origin, line) + ": key '" + key + "': " + msg);
}

string trim(const string& s) {
    const auto b = s.find_first_not_of(" \t\r");
    if (b == string::npos) return "";
    const auto e = s.find_last_not_of(" \t\r");
    return s.substr(b, e - b + 1);
}

void parse_value(const string& text, int& out, bool& ok) {
    char* end = nullptr;
    errno = 0;
    const long v = std::strtol(text.c_str(), &end, 10);
    ok = !text.empty() && *end == '\0' && errno == 0 && v >= -2147483647L && v <= 2147483647L;
    if (ok) out = static_cast<int>(v);
}

void parse_value(const string& text, double& out, bool& ok) {
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(text.c_str(), &end);
    ok = !text.empty() && *end == '\0' && errno == 0 && std::isfinite(v);
    if (ok) out = v;
}

void parse_value(const string& text, bool& out, bool& ok) {
    ok = text == "true" || text == "false";
    if (ok) out = text == "true";
}

void parse_value(const string& text, string& out, bool& ok) {
    ok = !text.empty();
    if (ok) out = text;
}

const char* type_hint(const int&) { return "an integer"; }
const char* type_hint(const double&) { return "a finite number"; }
const char* type_hint(const bool&) { return "true or false"; }
const char* type_hint(const string&) { return "a non-empty word"; }

string format_value(int v) { return std::to_string(v); }
string format_value(bool v) { return v ? "true" : "false"; }
string format_value(const string& v) { return v; }
// The shortest %g form that reads back as the same double.
string format_value(double v) {
    char buf[40];
    if (v == std::floor(v) && std::abs(v) < 1e15) {
        std::snprintf(buf, sizeof buf, "%.0f", v);
        return buf;
    }
    for (int precision = 1; precision <= 17; ++precision) {
        std::snprintf(buf, sizeof buf, "%.*g", precision, v);
        if (std::strtod(buf, nullptr) == v) break;
    }
    return buf;
}

string known_keys() {
    string out;
#define PARAM(type, name, def, doc) out += (out.empty() ? "" : ", ") + string(#name);
#include "params.def"
#undef PARAM
    return out;
}

// Sets one key; returns false when the key is unknown.
bool set_key(Params& p, const string& key, const string& value, const string& origin, int line) {
#define PARAM(type, name, def, doc)                                                    \
    if (key == #name) {                                                                \
        bool ok = false;                                                               \
        parse_value(value, p.name, ok);                                                \
        if (!ok) fail(origin, line, key, string("expected ") + type_hint(p.name) +     \
                                             ", got '" + value + "'");                 \
        return true;                                                                   \
    }
#include "params.def"
#undef PARAM
    return false;
}

void require_one_of(const string& origin, const string& key, const string& value,
                    std::initializer_list<const char*> allowed) {
    string list;
    for (const char* a : allowed) {
        if (value == a) return;
        list += (list.empty() ? "" : ", ") + string(a);
    }
    fail(origin, 0, key, "must be one of " + list + ", got '" + value + "'");
}

void require(bool condition, const string& origin, const string& key, const string& msg) {
    if (!condition) fail(origin, 0, key, msg);
}

}  // namespace

ConfigError unknown_choice(const string& key, const string& value) {
    return ConfigError("key '" + key + "': unknown value '" + value + "'");
}

void Params::validate(const string& where) const {
    require_one_of(where, "corner_order", corner_order, {"strongest", "library"});
    require_one_of(where, "motion_accumulation", motion_accumulation, {"16bit", "8bit_signed"});
    require_one_of(where, "homography_method", homography_method, {"lmeds", "ransac", "ransac_dlt"});
    require_one_of(where, "dbscan_normalise", dbscan_normalise, {"minmax", "image"});
    require_one_of(where, "dbscan_metric", dbscan_metric, {"l1", "l2"});
    require_one_of(where, "box_size_test", box_size_test, {"area", "sides"});
    require_one_of(where, "kalman_model", kalman_model, {"acceleration", "velocity"});
    require_one_of(where, "kalman_anchor", kalman_anchor, {"centre", "top_left"});
    require_one_of(where, "assign_to", assign_to, {"prediction", "last_box"});
    require_one_of(where, "new_tracks", new_tracks, {"unmatched", "outside_gate"});
    require_one_of(where, "detrend", detrend, {"linear", "mean"});
    require_one_of(where, "spectrum", spectrum, {"power", "magnitude"});
    require_one_of(where, "significance_test", significance_test, {"fisher", "exp_approx"});
    require(max_features >= 4, where, "max_features", "must be >= 4");
    require(max_features_per_kpx >= 0, where, "max_features_per_kpx", "must be >= 0");
    require(fast_threshold >= 1, where, "fast_threshold", "must be >= 1");
    require(fast_min_threshold >= 0 && fast_min_threshold <= fast_threshold, where, "fast_min_threshold",
            "must be 0 (fixed threshold) or in [1, fast_threshold]");
    require(min_matches >= 4, where, "min_matches", "must be >= 4 (a homography needs 4 matches)");
    require(lk_window >= 3, where, "lk_window", "must be >= 3");
    require(lk_levels >= 0, where, "lk_levels", "must be >= 0");
    require(lk_min_top_width >= 0, where, "lk_min_top_width", "must be >= 0 (0 = off)");
    require(homography_min_inliers >= 0, where, "homography_min_inliers", "must be >= 0");
    require(homography_max_shift >= 0, where, "homography_max_shift", "must be >= 0 (0 = no test)");
    require(homography_exclude_margin >= 0, where, "homography_exclude_margin", "must be >= 0");
    require(homography_grid_columns >= 0, where, "homography_grid_columns", "must be >= 0 (0 = off)");
    require(homography_per_cell >= 1, where, "homography_per_cell", "must be >= 1");
    require(motion_lowpass_frames >= 1, where, "motion_lowpass_frames", "must be >= 1");
    require(motion_blur_ksize >= 0, where, "motion_blur_ksize", "must be >= 0");
    require(motion_max_width >= 0, where, "motion_max_width", "must be >= 0 (0 = full resolution)");
    require(motion_small_stride >= 1, where, "motion_small_stride", "must be >= 1 (1 = every pixel)");
    require(motion_small_stride == 1 || motion_max_width == 0, where, "motion_small_stride",
            "needs motion_max_width = 0 (both reduce the dense D)");
    require(motion_stats_samples >= 0, where, "motion_stats_samples", "must be >= 0 (0 = every pixel)");
    require(!motion_sparse || motion_max_width == 0, where, "motion_sparse",
            "needs motion_max_width = 0 (motion_small_stride reduces the frames the sparse D does not serve)");
    require(!motion_sparse || motion_blur_ksize <= 1 || motion_blur_ksize % 2 == 1, where, "motion_sparse",
            "needs an odd motion_blur_ksize (or 0/1: no blur)");
    require(homography_ransac_px > 0, where, "homography_ransac_px", "must be > 0");
    require(dbscan_eps > 0, where, "dbscan_eps", "must be > 0");
    require(dbscan_min_points >= 1, where, "dbscan_min_points", "must be >= 1");
    require(kalman_frame_seconds >= 0, where, "kalman_frame_seconds", "must be >= 0 (0 = 1/fps)");
    require(track_timeout_frames >= 0, where, "track_timeout_frames", "must be >= 0");
    require(window_seconds > 0, where, "window_seconds", "must be > 0");
    require(history_frames == 0 || history_frames >= 8, where, "history_frames",
            "must be 0 (use window_seconds) or >= 8");
    require(significance_alpha > 0 && significance_alpha < 1, where, "significance_alpha",
            "must be in (0, 1)");
    require(band_min_hz < band_max_hz, where, "band_min_hz", "must be < band_max_hz");
    require(dbscan_eps_metres >= 0, where, "dbscan_eps_metres", "must be >= 0 (0 = off)");
    require(parallax_height_m >= 0, where, "parallax_height_m", "must be >= 0 (0 = off)");
    require(symmetry_min_correlation >= -1 && symmetry_min_correlation <= 1, where, "symmetry_min_correlation",
            "must be in [-1, 1]");
    require(symmetry_max_depression_deg >= 0 && symmetry_max_depression_deg <= 90, where,
            "symmetry_max_depression_deg", "must be in [0, 90]");
    require(upper_motion_min_depression_deg >= 0 && upper_motion_min_depression_deg <= 90, where,
            "upper_motion_min_depression_deg", "must be in [0, 90]");
    require(upper_motion_min_fraction >= 0 && upper_motion_min_fraction <= 1, where, "upper_motion_min_fraction",
            "must be in [0, 1]");
    require(signal_min_frames >= 0, where, "signal_min_frames", "must be >= 0 (0 = off)");
}

string Params::dump() const {
    string out;
#define PARAM(type, name, def, doc) out += string(#name) + " = " + format_value(name) + "\n";
#include "params.def"
#undef PARAM
    return out;
}

namespace {

constexpr int kMaxPresetNesting = 8;

const EmbeddedPreset* find_preset(const string& name) {
    for (const auto& preset : embedded_presets())
        if (preset.name == name) return &preset;
    return nullptr;
}

string preset_list() {
    string list;
    for (const auto& n : preset_names()) list += (list.empty() ? "" : ", ") + n;
    return list;
}

void apply_text(Params& params, const string& text, const string& origin, int depth);

// A `preset = NAME` line: that preset's lines apply at this point of the text.
void apply_included_preset(Params& params, const string& name, const string& origin, int line, int depth) {
    const EmbeddedPreset* preset = find_preset(name);
    if (!preset) fail(origin, line, "preset", "unknown preset '" + name + "' (known: " + preset_list() + ")");
    if (depth >= kMaxPresetNesting)
        fail(origin, line, "preset", "presets nested more than " + std::to_string(kMaxPresetNesting) + " deep");
    apply_text(params, preset->text, "preset:" + name, depth + 1);
}

void apply_text(Params& params, const string& text, const string& origin, int depth) {
    std::istringstream in(text);
    string raw;
    int line = 0;
    while (std::getline(in, raw)) {
        ++line;
        const string content = trim(raw.substr(0, raw.find('#')));
        if (content.empty()) continue;
        const auto eq = content.find('=');
        if (eq == string::npos)
            throw ConfigError(location(origin, line) + ": expected 'key = value', got '" +
                              content + "'");
        const string key = trim(content.substr(0, eq));
        const string value = trim(content.substr(eq + 1));
        if (key == "preset") apply_included_preset(params, value, origin, line, depth);
        else if (!set_key(params, key, value, origin, line))
            fail(origin, line, key, "unknown key (known keys: " + known_keys() + ", or preset)");
    }
    params.validate(origin);
}

}  // namespace

void apply_config_text(Params& params, const string& text, const string& origin) {
    apply_text(params, text, origin, 0);
}

void apply_config_file(Params& params, const string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw ConfigError(path + ": cannot read config file");
    std::ostringstream text;
    text << in.rdbuf();
    apply_config_text(params, text.str(), path);
}

void apply_preset(Params& params, const string& name) {
    const EmbeddedPreset* preset = find_preset(name);
    if (!preset) throw ConfigError("--preset: unknown preset '" + name + "' (known: " + preset_list() + ")");
    apply_text(params, preset->text, "preset:" + name, 1);
}

void apply_setting(Params& params, const string& assignment) {
    apply_config_text(params, assignment, "--set");
}

std::vector<string> preset_names() {
    std::vector<string> names;
    for (const auto& preset : embedded_presets()) names.push_back(preset.name);
    return names;
}

}  // namespace refdet
