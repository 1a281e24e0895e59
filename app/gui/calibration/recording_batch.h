#pragma once
// The calibration tabs that fit several recordings at once (wire, neural network) read them the
// same way: each recording converted to the fit's input, what the reader repaired shown with the
// file list, and the first recording's metadata kept (its system, its set) without its data.
#include <QLabel>
#include <QStringList>

#include <exception>
#include <memory>
#include <vector>

#include "app/gui/calibration/status_message.h"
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

// The tab's Open: lists the paths in `files` and reads them as above; null when one fails or
// none is given, with the message shown in msg.
template <class Input, class Convert>
std::shared_ptr<const std::vector<Input>> openRecordingBatch(const QStringList& paths, QLabel* files, StatusMessage* msg,
                                                             Recording& first, Convert convert) {
    files->setText(paths.join(QStringLiteral("\n")));
    std::vector<Input> inputs;
    try {
        inputs = readRecordingBatch<Input>(paths, files, first, convert);
    } catch (const std::exception& e) {
        msg->showError(QString::fromStdString(e.what()));
        return nullptr;
    }
    if (inputs.empty()) {
        msg->showError(QObject::tr("no recording chosen"));
        return nullptr;
    }
    return std::make_shared<const std::vector<Input>>(std::move(inputs));
}

} // namespace sma::gui
