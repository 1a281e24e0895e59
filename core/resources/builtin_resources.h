#pragma once
// The builtin parameter sets and waveforms. Their single source of truth is the
// JSON files under resources/ in the source tree; CMake embeds them at build time
// (cmake/EmbedResources.cmake), so the executables need no install step and never
// look for data files at run time.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace sma::resources {

// kind: "params" or "waveforms"; name: the file name without ".json".
std::optional<std::string_view> builtin(std::string_view kind, std::string_view name);
std::vector<std::string> builtinNames(std::string_view kind);

} // namespace sma::resources
