#include "filters/kalman_types.h"

namespace sma::kf {

const char* healthName(Health h)
{
    switch (h) {
    case Health::Ok: return "ok";
    case Health::Recovered: return "recovered";
    case Health::Skipped: return "skipped";
    case Health::Diverged: return "diverged";
    }
    return "unknown";
}

void FilterDiagnostics::report(Health h, const char* stage, const char* what, double value)
{
    if (h == Health::Ok) return;
    switch (h) {
    case Health::Recovered: ++recoveries; break;
    case Health::Skipped: ++skipped; break;
    case Health::Diverged: ++divergences; diverged = true; break;
    case Health::Ok: break;
    }
    last = DiagnosticEvent{h, stage, what, value};
    if (sink != nullptr) sink(sinkContext, last);
}

void FilterDiagnostics::clear()
{
    recoveries = 0;
    skipped = 0;
    divergences = 0;
    diverged = false;
    last = DiagnosticEvent{};
}

} // namespace sma::kf
