#include "app/gui/calibration/system_choice.h"

#include <stdexcept>

namespace sma::gui {

SystemChoice::SystemChoice(QWidget* parent) : QComboBox(parent) {
    addItem(tr("(the recording's, else spring)"), -1);
    addItem(tr("spring"), int(SystemKind::Spring));
    addItem(tr("beam"), int(SystemKind::Beam));
}

SystemKind SystemChoice::system(const Recording* rec) const {
    const int v = currentData().toInt();
    if (v >= 0) return static_cast<SystemKind>(v);
    if (rec)
        if (auto s = rec->meta("system")) {
            try {
                return parseSystemKind(*s);
            } catch (const std::invalid_argument& e) {
                throw std::invalid_argument(rec->source + ": metadata 'system': " + e.what());
            }
        }
    return SystemKind::Spring;
}

void SystemChoice::setSystem(SystemKind k) { setCurrentIndex(findData(int(k))); }

} // namespace sma::gui
