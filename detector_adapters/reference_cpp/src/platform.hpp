// What the drone knows about itself (docs/adapter-protocol.md, protocol 2): the platform.json
// the harness writes next to the frames. Every part is optional: real footage has none of it.
#pragma once
#include <optional>
#include <string>
#include <vector>
#include <opencv2/core.hpp>

namespace refdet {

struct PlatformFacts {
    std::optional<cv::Matx33d> K;          // camera intrinsics (pixels)
    std::vector<double> altitude_m;        // per frame: camera height above the ground plane
    std::vector<double> gimbal_pitch_deg;  // per frame: optical axis to the horizontal, < 0 below it

    // Altitude and pitch of input frame `index`, when the telemetry covers it.
    bool telemetry_at(int index, double& altitude, double& pitch_deg) const;
    // Depth along the optical axis of the ground point seen at the principal point of frame
    // `index` (A / sin(-pitch)); nullopt without K, telemetry, or when the axis misses the ground.
    std::optional<double> ground_depth_at_centre(int index) const;
};

// Reads a platform.json; throws InputError (frame_source.hpp) naming the file when it is not
// readable JSON of the documented shape. Unknown keys are ignored (later protocol versions).
PlatformFacts read_platform_facts(const std::string& path);

}  // namespace refdet
