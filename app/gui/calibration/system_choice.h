#pragma once
// The bias system a recording-based calibration models: "(the recording's)" - its `system`
// metadata, else spring, as the CLI does - or spring / beam explicitly.
#include <QComboBox>

#include "io/recording_data.h"
#include "model/sma_model.h"

namespace sma::gui {

class SystemChoice : public QComboBox {
    Q_OBJECT
public:
    explicit SystemChoice(QWidget* parent = nullptr);
    // Throws std::invalid_argument naming the file for an unknown `system` in the recording.
    SystemKind system(const Recording* rec) const;
    void setSystem(SystemKind k);  // explicit choice
};

} // namespace sma::gui
