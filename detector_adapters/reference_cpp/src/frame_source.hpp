// Input frames: a folder of PNGs read in name order, or a video file.
#pragma once
#include <memory>
#include <string>
#include <opencv2/core.hpp>

namespace refdet {

struct InputError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct InputFrame {
    int index = 0;
    cv::Mat image;      // empty when the frame could not be decoded
    std::string error;  // why `image` is empty
};

class FrameSource {
public:
    virtual ~FrameSource() = default;
    // False at the end of the input.
    virtual bool next(InputFrame& frame) = 0;
    // Frames per second stored in the file, or 0 when the input does not say.
    virtual double stored_fps() const { return 0.0; }
};

// Throws InputError (missing folder, no PNGs, unreadable video, a video without frames).
std::unique_ptr<FrameSource> open_frames_dir(const std::string& dir);
std::unique_ptr<FrameSource> open_video(const std::string& path);

}  // namespace refdet
