#pragma once
// The data every live view draws from: one table of the rig's measured channels, one of
// the filter's estimates (with the wire voltage they were computed from, for the XY
// views), and the event markers. Only what is drawn is kept, and bounded: the last 20
// minutes at full resolution, the rest as min/max history (sample_table.h; both tables stay
// below ~35 MB at 100 Hz however long the run). The recording itself is on disk. Filled from the session's blocks during a run, or from a
// recording's rows in replay. GUI thread only.
#include <QObject>

#include <memory>

#include "app/session/estimate_block.h"
#include "devices/common/sample_blocks.h"
#include "io/recording_data.h"
#include "widgets/plot/event_log.h"
#include "widgets/plot/sample_table.h"

namespace sma::gui {

// Column indices of LiveData::measured().
namespace mcol {
inline constexpr int Vcmd = 0, VT = 1, Vsma = 2, R = 3, delta = 4;
}
// Column indices of LiveData::estimates().
namespace ecol {
inline constexpr int T = 0, sigma = 1, xi = 2, xiS = 3, delta = 4, deltaSd = 5, Rpred = 6, innov = 7, nis = 8,
                     Vsma = 9;
// The DAQ board's own estimate (issue 22; NaN when it runs none): the "on-board" traces.
inline constexpr int deltaOnboard = 10, Tonboard = 11, sigmaOnboard = 12;
}

class LiveData : public QObject {
    Q_OBJECT
public:
    explicit LiveData(QObject* parent = nullptr);

    ui::SampleTable& measured() { return measured_; }
    ui::SampleTable& estimates() { return estimates_; }
    ui::EventLog& events() { return events_; }

    // Empties the tables; live runs keep the bounded history (the default), replay every
    // row (ui::Retention::keepAll(): the recording is in memory anyway, and zooming into it
    // should show its samples).
    void clear(const ui::Retention& retention = {});
    void addMeasured(const dev::RigBlockPtr& block);
    void addEstimates(const app::EstimateBlockPtr& block);
    void addEvent(double t_s, const QString& text) { events_.add(t_s, text); }
    // Replay: rows [from, to) of a recording (estimate columns when it has them).
    void addRecordingRows(const Recording& rec, std::size_t from, std::size_t to);
    void setRecordingEvents(const Recording& rec);

private:
    ui::SampleTable measured_;
    ui::SampleTable estimates_;
    ui::EventLog events_;
};

} // namespace sma::gui
