#pragma once
// Which parameter set a calibration starts from: a builtin name (loadParams) or a JSON file,
// typed or browsed. Optionally a first entry "(the recording's set)" that means: the set the
// recording names in its metadata ("params", or the full "params_json" the simulator embeds),
// else the thesis default - the same rule as `smasense-cli calibrate q-sweep`.
#include <QWidget>

#include <string>

#include "io/recording_data.h"
#include "model/material_params.h"

class QComboBox;

namespace sma::gui {

class ParamsPicker : public QWidget {
    Q_OBJECT
public:
    explicit ParamsPicker(bool offerRecordingsSet = false, QWidget* parent = nullptr);

    QString spec() const;          // builtin name or path; empty for "(the recording's set)"
    void setSpec(const QString& s);
    // The set, validated; throws (the message names the file or the field). rec is used for
    // "(the recording's set)"; label gets what was loaded, for messages and records.
    MaterialParams load(const Recording* rec = nullptr, std::string* label = nullptr) const;

signals:
    void changed();

private:
    QComboBox* combo_;
    bool offerRecordings_;
};

} // namespace sma::gui
