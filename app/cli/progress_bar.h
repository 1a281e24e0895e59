#pragma once
// A one-line progress bar on stderr, drawn only when stderr is a terminal (a script's or a
// pipe's stderr stays clean): "  label [#####-----]  50 %  detail  ETA 0:42". The ETA is the
// elapsed time times what is left over what is done, shown once a few percent are done.
#include <chrono>
#include <string>

namespace sma::cli {

class ProgressBar {
public:
    explicit ProgressBar(std::string label, bool withEta = false);
    ~ProgressBar() { finish(); }
    ProgressBar(const ProgressBar&) = delete;
    ProgressBar& operator=(const ProgressBar&) = delete;
    void update(double fraction, const std::string& detail);
    void finish();  // ends the line (if one was drawn)
    bool shown() const { return on_; }

private:
    std::string label_;
    bool on_, eta_;
    bool drawn_ = false;
    std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// "m:ss" (or "h:mm:ss") of a duration in seconds.
std::string clockText(double seconds);

} // namespace sma::cli
