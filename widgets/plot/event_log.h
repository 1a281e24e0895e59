#pragma once
// The event markers of a run (operator notes, start/stop, faults): appended by the session,
// stored in the recording as `# event:` lines, drawn as vertical markers on every plot.
#include <QString>

#include <cstdint>
#include <vector>

namespace sma::ui {

struct EventMarker {
    double t_s = 0.0;
    QString text;
};

class EventLog {
public:
    void add(double t_s, const QString& text) {
        events_.push_back({t_s, text});
        ++version_;
    }
    void clear() {
        events_.clear();
        ++version_;
    }
    const std::vector<EventMarker>& events() const { return events_; }
    std::uint64_t version() const { return version_; }

private:
    std::vector<EventMarker> events_;
    std::uint64_t version_ = 0;
};

} // namespace sma::ui
