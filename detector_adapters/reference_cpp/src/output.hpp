// The per-frame JSON line (docs/reference-detector.md, docs/adapter-protocol.md).
#pragma once
#include <string>

#include "pipeline.hpp"

namespace refdet {

// One line without the trailing newline. with_timings = false leaves out "timings_ms",
// the only part of the line that depends on the wall clock.
std::string format_frame_line(int frame, const FrameResult& result, bool with_timings);
// The line for an input frame that could not be read or used.
std::string format_skipped_line(int frame, const std::string& reason);

}  // namespace refdet
