#include "platform.hpp"

#include <cmath>

#include "frame_source.hpp"

namespace refdet {

bool PlatformFacts::telemetry_at(int index, double& altitude, double& pitch_deg) const {
    if (index < 0 || index >= static_cast<int>(altitude_m.size()) || index >= static_cast<int>(gimbal_pitch_deg.size()))
        return false;
    altitude = altitude_m[index];
    pitch_deg = gimbal_pitch_deg[index];
    return std::isfinite(altitude) && std::isfinite(pitch_deg) && altitude > 0;
}

std::optional<double> PlatformFacts::ground_depth_at_centre(int index) const {
    double altitude = 0, pitch = 0;
    if (!K || !telemetry_at(index, altitude, pitch)) return std::nullopt;
    const double down = std::sin(-pitch * CV_PI / 180.0);
    if (down < 0.05) return std::nullopt;  // the axis (nearly) misses the ground
    return altitude / down;
}

namespace {

std::vector<double> numbers(const cv::FileNode& node, const std::string& path, const std::string& key) {
    std::vector<double> out;
    if (node.empty() || node.isNone()) return out;
    if (!node.isSeq()) throw InputError(path + ": key '" + key + "': must be a list of numbers");
    for (const auto& item : node) {
        if (!item.isReal() && !item.isInt()) throw InputError(path + ": key '" + key + "': must be a list of numbers");
        out.push_back(static_cast<double>(item));
    }
    return out;
}

}  // namespace

PlatformFacts read_platform_facts(const std::string& path) {
    cv::FileStorage fs;
    try {
        if (!fs.open(path, cv::FileStorage::READ | cv::FileStorage::FORMAT_JSON))
            throw InputError(path + ": cannot read the platform facts");
    } catch (const cv::Exception& e) {
        throw InputError(path + ": not valid platform JSON (" + e.err + ")");
    }
    PlatformFacts facts;
    const cv::FileNode camera = fs["camera"];
    if (!camera.empty() && camera.isMap() && !camera["K"].empty()) {
        std::vector<double> k;
        for (const auto& row : camera["K"]) {
            const std::vector<double> r = numbers(row, path, "camera.K");
            k.insert(k.end(), r.begin(), r.end());
        }
        if (k.size() != 9) throw InputError(path + ": key 'camera.K': must be 3 rows of 3 numbers");
        facts.K = cv::Matx33d(k.data());
    }
    const cv::FileNode telemetry = fs["telemetry"];
    if (!telemetry.empty() && telemetry.isMap()) {
        facts.altitude_m = numbers(telemetry["altitude_m"], path, "telemetry.altitude_m");
        facts.gimbal_pitch_deg = numbers(telemetry["gimbal_pitch_deg"], path, "telemetry.gimbal_pitch_deg");
    }
    return facts;
}

}  // namespace refdet
