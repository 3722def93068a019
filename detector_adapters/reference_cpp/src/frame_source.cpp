#include "frame_source.hpp"

#include <algorithm>
#include <filesystem>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <vector>

namespace refdet {
namespace fs = std::filesystem;
namespace {

class PngFolder : public FrameSource {
public:
    explicit PngFolder(std::vector<fs::path> files) : files_(std::move(files)) {}
    bool next(InputFrame& frame) override {
        if (next_ >= files_.size()) return false;
        frame.index = static_cast<int>(next_);
        frame.image = cv::imread(files_[next_].string(), cv::IMREAD_COLOR);
        frame.error = frame.image.empty() ? "unreadable frame " + files_[next_].filename().string() : "";
        ++next_;
        return true;
    }

private:
    std::vector<fs::path> files_;
    size_t next_ = 0;
};

class Video : public FrameSource {
public:
    Video(cv::VideoCapture capture, cv::Mat first) : capture_(std::move(capture)), pending_(std::move(first)) {}
    bool next(InputFrame& frame) override {
        if (pending_.empty() && !capture_.read(pending_)) return false;
        frame.index = index_++;
        frame.image = pending_;
        frame.error.clear();
        pending_ = cv::Mat();
        return true;
    }
    double stored_fps() const override { return capture_.get(cv::CAP_PROP_FPS); }

private:
    cv::VideoCapture capture_;
    cv::Mat pending_;
    int index_ = 0;
};

}  // namespace

std::unique_ptr<FrameSource> open_frames_dir(const std::string& dir) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) throw InputError(dir + ": not a folder of frames");
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
        std::string ext = entry.path().extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
        if (entry.is_regular_file() && ext == ".png") files.push_back(entry.path());
    }
    if (ec) throw InputError(dir + ": cannot list folder: " + ec.message());
    if (files.empty()) throw InputError(dir + ": no .png frames (zero frames)");
    std::sort(files.begin(), files.end(),
              [](const fs::path& a, const fs::path& b) { return a.filename().string() < b.filename().string(); });
    return std::make_unique<PngFolder>(std::move(files));
}

std::unique_ptr<FrameSource> open_video(const std::string& path) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) throw InputError(path + ": no such video file");
    // FFmpeg first (no GStreamer probing), then whatever backend will take it; backends'
    // own complaints are silenced, the error below says what failed.
    const auto level = cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
    cv::VideoCapture capture(path, cv::CAP_FFMPEG);
    if (!capture.isOpened()) capture.open(path, cv::CAP_ANY);
    cv::utils::logging::setLogLevel(level);
    if (!capture.isOpened()) throw InputError(path + ": cannot open video (unreadable or unsupported)");
    cv::Mat first;
    if (!capture.read(first) || first.empty()) throw InputError(path + ": video has zero readable frames");
    return std::make_unique<Video>(std::move(capture), std::move(first));
}

}  // namespace refdet
