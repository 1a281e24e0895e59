#pragma once
// "Apply to parameter set…": the calibrated set goes into a NEW file, never over the set it
// started from nor over any other existing file (calibration_record.h does the checks and the
// writing; this is the GUI's side of it - the file dialog and the message).
#include <QString>

#include <functional>

#include "model/material_params.h"

class QWidget;

namespace sma::gui {

class StatusMessage;

// Asks for a new file name (the dialog does not offer to replace: an existing name is refused
// afterwards with the core's message). Empty if the user cancelled.
QString askNewParamsFile(QWidget* parent, const QString& inputSpec, const QString& suggestedName);

// Names the set after the file, then cal::writeCalibratedParams(p, out, inputSpec) without
// overwrite. Returns the error message (naming the file), empty on success.
QString writeNewParams(MaterialParams p, const QString& out, const QString& inputSpec);

// An Apply's writing and its message: writeNewParams(calibrated(), ...) - calibrated may throw -
// then the error or `writtenText` shown in msg. Returns the error, empty when written.
QString writeNewParamsShown(StatusMessage* msg, const std::function<MaterialParams()>& calibrated, const QString& out,
                            const QString& inputSpec, const QString& writtenText);

} // namespace sma::gui
