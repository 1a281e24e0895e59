#pragma once
// The calibration tabs that fit several recordings at once (wire, neural network) read them the
// same way: each recording converted to the fit's input, what the reader repaired shown with the
// file list, and the first recording's metadata kept (its system, its set) without its data.
#include <QLabel>
#include <QStringList>

#include <vector>

#include "app/gui/recording_warnings.h"
#include "io/recording_reader.h"

namespace sma::gui {

// convert(Recording&) -> Input for each path, in order; throws what the reader or convert throws
// (the message names the file). `first` receives the first recording without its rows.
template <class Input, class Convert>
std::vector<Input> readRecordingBatch(const QStringList& paths, QLabel* files, Recording& first, Convert convert) {
    std::vector<Input> inputs;
    for (const QString& path : paths) {
        Recording rec = readRecording(path.toStdString());
        if (!rec.warnings.empty()) showWithWarnings(files, paths.join(QStringLiteral("\n")), rec.warnings);
        inputs.push_back(convert(rec));
        rec.data.clear();
        if (inputs.size() == 1) first = std::move(rec);
    }
    return inputs;
}

} // namespace sma::gui
