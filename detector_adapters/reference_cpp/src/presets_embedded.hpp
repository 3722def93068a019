// The preset config files (presets/*.cfg), compiled into the binary by CMake.
#pragma once
#include <string>
#include <vector>

namespace refdet {

struct EmbeddedPreset {
    std::string name;  // file name without ".cfg"
    std::string text;  // the file's contents
};

const std::vector<EmbeddedPreset>& embedded_presets();

}  // namespace refdet
