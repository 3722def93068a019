// Pipeline parameters: one struct, defaults from params.def only, loaded from
// "key = value" config files and named presets (presets/*.cfg, embedded at build time).
#pragma once
#include <stdexcept>
#include <string>
#include <vector>

namespace refdet {

using string = std::string;

struct Params {
#define PARAM(type, name, def, doc) type name = def;
#include "params.def"
#undef PARAM

    // Throws ConfigError naming `where` when an enumeration or range is invalid.
    void validate(const std::string& where) const;
    // Every key with its current value, one "key = value" line each, in params.def order.
    std::string dump() const;
};

// A config problem; what() reads "file:line: key 'k': message".
struct ConfigError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// What a stage's strategy factory throws for an enumeration value it has no strategy for
// (what() reads "key 'k': unknown value 'v'"); validate() refuses such values first, this
// guards Params set in code.
ConfigError unknown_choice(const std::string& key, const std::string& value);

// Applies "key = value" lines (# comments, blank lines allowed) onto `params`; a line
// `preset = NAME` applies that preset's lines at that point (so a preset can build on
// another). `origin` names the text in errors (a file path or "preset:NAME").
void apply_config_text(Params& params, const std::string& text, const std::string& origin);
void apply_config_file(Params& params, const std::string& path);
void apply_preset(Params& params, const std::string& name);
// One "key=value" override from the command line.
void apply_setting(Params& params, const std::string& assignment);

std::vector<std::string> preset_names();

}  // namespace refdet
