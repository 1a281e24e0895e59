#include "io/recording_inputs.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <system_error>

namespace sma {
namespace fs = std::filesystem;

namespace {
bool isCsvName(const fs::path& p) {
    std::string ext = p.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext == ".csv";
}

// The same file through different spellings (./a.csv, dir/../a.csv) counts once.
std::string identity(const std::string& path) {
    std::error_code ec;
    const fs::path c = fs::weakly_canonical(path, ec);
    return ec ? path : c.string();
}
} // namespace

std::vector<std::string> recordingsInFolder(const std::string& dir) {
    std::error_code ec;
    fs::directory_iterator it(dir, ec);
    if (ec) throw std::runtime_error("cannot list the folder (" + ec.message() + ")");
    std::vector<std::string> out;
    for (const fs::directory_entry& e : it) {
        std::error_code fec;
        if (e.is_regular_file(fec) && isCsvName(e.path())) out.push_back(e.path().string());
    }
    std::sort(out.begin(), out.end());
    return out;
}

RecordingInputs expandRecordingInputs(const std::vector<std::string>& values) {
    RecordingInputs r;
    r.batch = values.size() > 1;
    std::set<std::string> seen;
    auto add = [&](const std::string& file) {
        if (seen.insert(identity(file)).second) r.files.push_back(file);
        else r.notes.push_back(file + " is named twice (analysed once)");
    };
    for (const std::string& v : values) {
        std::error_code ec;
        if (fs::is_directory(v, ec)) {
            r.batch = true;
            try {
                const std::vector<std::string> files = recordingsInFolder(v);
                if (files.empty()) r.problems.push_back({v, "the folder holds no recording (*.csv)"});
                for (const auto& f : files) add(f);
            } catch (const std::runtime_error& e) {
                r.problems.push_back({v, e.what()});
            }
        } else if (fs::exists(v, ec)) {
            add(v);  // a file (the reader refuses what is not a regular one, naming it)
        } else {
            r.problems.push_back({v, "no such file or folder"});
        }
    }
    return r;
}

} // namespace sma
