#include "app/gui/calibration/system_choice.h"

#include <stdexcept>

#include "io/recording_params.h"

namespace sma::gui {

SystemChoice::SystemChoice(QWidget* parent) : QComboBox(parent) {
    addItem(tr("(the recording's, else spring)"), -1);
    addItem(tr("spring"), int(SystemKind::Spring));
    addItem(tr("beam"), int(SystemKind::Beam));
}

SystemKind SystemChoice::system(const Recording* rec) const {
    const int v = currentData().toInt();
    if (v >= 0) return static_cast<SystemKind>(v);
    return rec ? systemOfRecording(*rec) : SystemKind::Spring;
}

void SystemChoice::setSystem(SystemKind k) { setCurrentIndex(findData(int(k))); }

} // namespace sma::gui
