#include "app/gui/recording_warnings.h"

#include <QStringList>

namespace sma::gui {

QString withWarnings(const QString& text, const std::vector<std::string>& warnings) {
    QString out = text;
    for (const auto& w : warnings) out += QStringLiteral("\n⚠ ") + QString::fromStdString(w);
    return out;
}

void showWithWarnings(QLabel* label, const QString& text, const std::vector<std::string>& warnings) {
    QStringList tips;
    for (const auto& w : warnings) tips << QString::fromStdString(w);
    label->setText(withWarnings(text, warnings));
    label->setStyleSheet(warnings.empty() ? QString() : QStringLiteral("color:#d55e00"));
    label->setToolTip(tips.join(QLatin1Char('\n')));
}

} // namespace sma::gui
