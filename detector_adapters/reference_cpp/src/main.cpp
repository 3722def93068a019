// wavebench-refdet: the paper's waving detector on a folder of PNG frames or a video,
// one JSON line per input frame on stdout (docs/reference-detector.md).
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <opencv2/core.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <string>
#include <vector>

#include "frame_source.hpp"
#include "output.hpp"
#include "params.hpp"
#include "pipeline.hpp"

namespace {

const char* kUsage =
    "usage: wavebench-refdet (--frames DIR | --video FILE) [--fps F]\n"
    "                        [--preset NAME] [--config FILE] [--set KEY=VALUE] ...\n"
    "                        [--no-timings] [--reference-path] [--threads N] [--clock wall|cpu]\n"
    "                        [--platform FILE]\n"
    "       wavebench-refdet --dump-config [--preset/--config/--set ...]\n"
    "       wavebench-refdet --list-presets\n"
    "Presets, config files and --set apply in command-line order over the defaults\n"
    "(the paper's text). --fps is required with --frames; a video's stored rate is used\n"
    "when --fps is not given. --no-timings drops timings_ms (then the output is\n"
    "byte-identical between runs). --reference-path uses straightforward implementations\n"
    "(brute-force DBSCAN, per-pixel box sums, no pyramid reuse, uncached DFT twiddles).\n"
    "--clock cpu times stages by this thread's CPU time instead of the wall clock (default).\n"
    "--threads sets OpenCV's thread count (default 1).\n"
    "--platform reads the platform facts (platform.json, adapter protocol 2: K, per-frame\n"
    "altitude and gimbal pitch); only parameters that ask for them use them.\n";

struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct Options {
    std::string frames_dir, video, platform;
    double fps = 0;
    bool fps_given = false, timings = true, reference = false, dump_config = false, list_presets = false;
    int threads = 1;
    refdet::Clock clock = refdet::Clock::Wall;
};

double parse_fps(const std::string& text) {
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || errno != 0 || !std::isfinite(v) || v <= 0 || v > 1000)
        throw UsageError("--fps: must be a number in (0, 1000], got '" + text + "'");
    return v;
}

int parse_threads(const std::string& text) {
    char* end = nullptr;
    const long v = std::strtol(text.c_str(), &end, 10);
    if (text.empty() || *end != '\0' || v < 1 || v > 64)
        throw UsageError("--threads: must be an integer in [1, 64], got '" + text + "'");
    return static_cast<int>(v);
}

refdet::Clock parse_clock(const std::string& text) {
    if (text == "wall") return refdet::Clock::Wall;
    if (text == "cpu") return refdet::Clock::ThreadCpu;
    throw UsageError("--clock: must be wall or cpu, got '" + text + "'");
}

// Parses argv; applies presets, config files and settings onto `params` in order.
Options parse_arguments(int argc, char** argv, refdet::Params& params) {
    Options o;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) throw UsageError(arg + ": missing value");
            return argv[++i];
        };
        if (arg == "--frames") o.frames_dir = value();
        else if (arg == "--video") o.video = value();
        else if (arg == "--platform") o.platform = value();
        else if (arg == "--fps") { o.fps = parse_fps(value()); o.fps_given = true; }
        else if (arg == "--preset") refdet::apply_preset(params, value());
        else if (arg == "--config") refdet::apply_config_file(params, value());
        else if (arg == "--set") refdet::apply_setting(params, value());
        else if (arg == "--no-timings") o.timings = false;
        else if (arg == "--reference-path") o.reference = true;
        else if (arg == "--threads") o.threads = parse_threads(value());
        else if (arg == "--clock") o.clock = parse_clock(value());
        else if (arg == "--dump-config") o.dump_config = true;
        else if (arg == "--list-presets") o.list_presets = true;
        else if (arg == "--help" || arg == "-h") { std::cout << kUsage; std::exit(0); }
        else throw UsageError("unknown argument '" + arg + "'");
    }
    if (o.dump_config || o.list_presets) return o;
    if (o.frames_dir.empty() == o.video.empty()) throw UsageError("give exactly one of --frames DIR or --video FILE");
    if (!o.frames_dir.empty() && !o.fps_given) throw UsageError("--fps is required with --frames");
    return o;
}

int run(const Options& o, const refdet::Params& params) {
    auto source = o.video.empty() ? refdet::open_frames_dir(o.frames_dir) : refdet::open_video(o.video);
    double fps = o.fps;
    if (!o.fps_given) {
        fps = source->stored_fps();
        if (!std::isfinite(fps) || fps <= 0 || fps > 1000)
            throw UsageError(o.video + ": the video stores no usable frame rate; give --fps");
    }
    cv::setNumThreads(o.threads);
    refdet::Pipeline pipeline(params, fps, {o.reference, o.clock});
    if (!o.platform.empty()) pipeline.set_platform(refdet::read_platform_facts(o.platform));
    refdet::InputFrame frame;
    cv::Size size;
    while (source->next(frame)) {
        std::string line;
        if (frame.image.empty()) {
            line = refdet::format_skipped_line(frame.index, frame.error);
            std::cerr << "wavebench-refdet: frame " << frame.index << " skipped: " << frame.error << "\n";
        } else if (!size.empty() && frame.image.size() != size) {
            const std::string reason = "frame size " + std::to_string(frame.image.cols) + "x" +
                                       std::to_string(frame.image.rows) + " differs from the first frame's " +
                                       std::to_string(size.width) + "x" + std::to_string(size.height);
            line = refdet::format_skipped_line(frame.index, reason);
            std::cerr << "wavebench-refdet: frame " << frame.index << " skipped: " << reason << "\n";
        } else {
            size = frame.image.size();
            line = refdet::format_frame_line(frame.index, pipeline.process(frame.image, frame.index), o.timings);
        }
        std::fputs(line.c_str(), stdout);
        std::fputc('\n', stdout);
        std::fflush(stdout);
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    // OpenCV's own warnings (e.g. GStreamer probing a non-video) would bury our message.
    cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
    try {
        refdet::Params params;
        const Options options = parse_arguments(argc, argv, params);
        if (options.list_presets) {
            for (const auto& name : refdet::preset_names()) std::cout << name << "\n";
            return 0;
        }
        if (options.dump_config) {
            std::cout << params.dump();
            return 0;
        }
        return run(options, params);
    } catch (const UsageError& e) {
        std::cerr << "wavebench-refdet: error: " << e.what() << "\n" << kUsage;
        return 2;
    } catch (const refdet::ConfigError& e) {
        std::cerr << "wavebench-refdet: error: " << e.what() << "\n";
        return 2;
    } catch (const refdet::InputError& e) {
        std::cerr << "wavebench-refdet: error: " << e.what() << "\n";
        return 3;
    } catch (const std::exception& e) {
        std::cerr << "wavebench-refdet: internal error: " << e.what() << "\n";
        return 4;
    }
}
