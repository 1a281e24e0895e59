#pragma once
// The recordings a batch names: `--in` values that are files or folders (issue 24, item 4). A
// folder stands for every recording in it - its *.csv files (any case), not its subfolders, in
// name order - so `smasense-cli estimate --in session-folder/` and the GUI's "open a folder" take
// the same files. Nothing is dropped without a word: a folder without recordings, a path that
// is neither a file nor a folder and a file named twice are each reported.
#include <string>
#include <vector>

namespace sma {

// *.csv regular files directly in dir, sorted by name (full paths: dir/name). Throws
// std::runtime_error (the reason, without the path) when dir cannot be listed.
std::vector<std::string> recordingsInFolder(const std::string& dir);

struct RecordingInputs {
    std::vector<std::string> files;      // what to analyse, in the order given (folders expanded)
    struct Problem {
        std::string path, message;       // a value that gives no recording, and why
    };
    std::vector<Problem> problems;
    std::vector<std::string> notes;      // "<file> is named twice (analysed once)"
    bool batch = false;                  // more than one value, or a folder: one row per recording
};

// Expands values in order; a file named again (by itself or through a folder) is analysed once,
// with a note. A value that does not exist is a problem, not an exception (the caller reports it
// with the bad recordings and goes on).
RecordingInputs expandRecordingInputs(const std::vector<std::string>& values);

} // namespace sma
