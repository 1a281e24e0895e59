#include "app/session/rig_files.h"

#include <filesystem>
#include <system_error>

namespace sma::app {
namespace fs = std::filesystem;

std::vector<std::string> rigSearchDirs() {
    std::vector<std::string> dirs;
    std::error_code ec;
    // The installed layout is relative to the binary (GNUInstallDirs: bin/ and share/smasense/).
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        const fs::path installed = (exe.parent_path() / SMA_DATA_FROM_BINDIR / "rigs").lexically_normal();
        if (fs::is_directory(installed, ec)) dirs.push_back(installed.string());
    }
    const fs::path source = fs::path(SMA_SOURCE_RESOURCE_DIR) / "rigs";
    if (fs::is_directory(source, ec) && (dirs.empty() || fs::path(dirs.front()) != source)) dirs.push_back(source.string());
    return dirs;
}

std::string resolveRigFile(const std::string& spec) {
    std::error_code ec;
    if (spec.empty() || fs::exists(spec, ec) || spec.find('/') != std::string::npos) return spec;
    const std::string file = fs::path(spec).extension() == ".json" ? spec : spec + ".json";
    for (const std::string& dir : rigSearchDirs())
        if (fs::is_regular_file(fs::path(dir) / file, ec)) return (fs::path(dir) / file).string();
    return spec;
}

} // namespace sma::app
