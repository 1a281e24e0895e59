#include "app/session/recording_export.h"

#include <cmath>
#include <sstream>

#include "io/recording_reader.h"
#include "io/recording_writer.h"

namespace sma::app {

std::size_t exportRecordingRange(const Recording& rec, const std::string& outPath, double t0, double t1) {
    RecordingMetadata md;
    for (const auto& kv : rec.metadata)
        if (kv.first != "format_version") md.push_back(kv);
    const std::string range = formatMetadataNumber(std::isfinite(t0) ? t0 : 0.0) + " .. " +
                              formatMetadataNumber(std::isfinite(t1) ? t1 : 0.0) + " s of " + rec.source;
    if (std::isfinite(t0) || std::isfinite(t1)) md.emplace_back("exported_range", range);
    RecordingWriter w(outPath, md, rec.columns);
    const std::vector<double>* t = rec.column("t_s");
    std::vector<double> row(rec.columns.size());
    std::size_t n = 0;
    std::size_t ev = 0;
    auto eventsUpTo = [&](double tt) {
        while (ev < rec.events.size() && !(rec.events[ev].t_s > tt)) {
            const auto& e = rec.events[ev++];
            if (!(e.t_s < t0)) w.appendEvent(e.t_s, e.text);
        }
    };
    for (std::size_t r = 0; r < rec.rows(); ++r) {
        const double tr = t ? (*t)[r] : double(r);
        // Inclusive, with a tolerance far below any sample spacing: a recorded 3.9999999999999996
        // is the 4 s sample (times are differences of device clocks).
        constexpr double tol = 1e-9;
        if (tr < t0 - tol || tr > t1 + tol) continue;
        eventsUpTo(tr);
        for (std::size_t c = 0; c < rec.columns.size(); ++c) row[c] = rec.data[c][r];
        w.appendRow(row.data(), row.size());
        ++n;
    }
    eventsUpTo(t1);
    w.close();
    return n;
}

std::size_t exportRecordingRange(const std::string& inPath, const std::string& outPath, double t0, double t1) {
    return exportRecordingRange(readRecording(inPath), outPath, t0, t1);
}

} // namespace sma::app
