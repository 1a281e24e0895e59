#include "widgets/editors/number_edit.h"

#include <QKeyEvent>

#include <charconv>
#include <cmath>
#include <limits>

#include "io/number_format.h"

namespace sma::ui {

NumberEdit::NumberEdit(QWidget* parent) : QLineEdit(parent) {
    connect(this, &QLineEdit::textEdited, this, &NumberEdit::onText);
    setMinimumWidth(90);
}

NumberEdit::NumberEdit(double value, QWidget* parent) : NumberEdit(parent) { setValue(value); }

QString NumberEdit::format(double v) {
    if (std::isnan(v)) return QStringLiteral("nan");
    return QString::fromStdString(formatShortest(v));
}

bool NumberEdit::parse(const QString& text, double& out) {
    const QByteArray b = text.trimmed().toLatin1();
    if (b.isEmpty()) return false;
    const char* first = b.constData();
    if (*first == '+') ++first;
    auto [p, ec] = std::from_chars(first, b.constData() + b.size(), out);
    return ec == std::errc() && p == b.constData() + b.size() && std::isfinite(out);
}

void NumberEdit::setValue(double v) {
    setText(format(v));
    onText();
}

double NumberEdit::value() const {
    double v;
    return parse(text(), v) ? v : std::numeric_limits<double>::quiet_NaN();
}

bool NumberEdit::isNumber() const {
    double v;
    return parse(text(), v);
}

void NumberEdit::onText() {
    const bool ok = isNumber();
    setStyleSheet(ok ? QString() : QStringLiteral("QLineEdit{border:1px solid #d55e00;background:#fff0e8}"));
    if (ok) emit valueEdited(value());
}

void NumberEdit::keyPressEvent(QKeyEvent* e) {
    if ((e->key() == Qt::Key_Up || e->key() == Qt::Key_Down) && isNumber()) {
        const double v = value();
        // Step one unit of the last shown decimal place (0.1 for "3.5", 1 for "60").
        const QString t = text().trimmed();
        const int dot = t.indexOf(QLatin1Char('.'));
        const int e10 = t.indexOf(QLatin1Char('e'), 0, Qt::CaseInsensitive);
        double step = 1.0;
        if (dot >= 0 && e10 < 0) step = std::pow(10.0, -(t.size() - dot - 1));
        else if (e10 >= 0) step = std::abs(v) * 0.01;
        if (e->modifiers() & Qt::ShiftModifier) step *= 10;
        const double next = v + (e->key() == Qt::Key_Up ? step : -step);
        setValue(step >= 1e-12 && dot >= 0 && e10 < 0 ? std::round(next / step) * step : next);
        emit textEdited(text());
        e->accept();
        return;
    }
    QLineEdit::keyPressEvent(e);
}

} // namespace sma::ui
