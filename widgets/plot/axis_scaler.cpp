#include "widgets/plot/axis_scaler.h"

#include <algorithm>
#include <cmath>

namespace sma::ui {

QString toString(AxisMode m) {
    switch (m) {
    case AxisMode::Auto: return QStringLiteral("auto");
    case AxisMode::ExpandOnly: return QStringLiteral("expand");
    case AxisMode::Fixed: return QStringLiteral("fixed");
    }
    return QStringLiteral("auto");
}

AxisMode axisModeFromString(const QString& s) {
    if (s == QLatin1String("expand")) return AxisMode::ExpandOnly;
    if (s == QLatin1String("fixed")) return AxisMode::Fixed;
    return AxisMode::Auto;
}

void AxisScaler::setMode(AxisMode m) {
    mode_ = m;
    haveSeen_ = false;
}

void AxisScaler::setFixed(double lo, double hi) {
    if (!(std::isfinite(lo) && std::isfinite(hi))) return;
    if (hi < lo) std::swap(lo, hi);
    if (hi == lo) hi = lo + 1.0;
    mode_ = AxisMode::Fixed;
    lo_ = lo;
    hi_ = hi;
}

void AxisScaler::update(double dataLo, double dataHi) {
    if (mode_ == AxisMode::Fixed) return;
    if (!(std::isfinite(dataLo) && std::isfinite(dataHi))) return; // keep the last range
    if (mode_ == AxisMode::ExpandOnly) {
        if (!haveSeen_) {
            seenLo_ = dataLo;
            seenHi_ = dataHi;
            haveSeen_ = true;
        }
        seenLo_ = std::min(seenLo_, dataLo);
        seenHi_ = std::max(seenHi_, dataHi);
        dataLo = seenLo_;
        dataHi = seenHi_;
    }
    double span = dataHi - dataLo;
    if (!(span > 0)) span = std::max(std::abs(dataLo) * 0.1, 1e-3);
    lo_ = dataLo - 0.05 * span;
    hi_ = dataHi + 0.05 * span;
}

QJsonObject AxisScaler::toJson() const {
    QJsonObject o;
    o[QStringLiteral("mode")] = toString(mode_);
    if (mode_ == AxisMode::Fixed) {
        o[QStringLiteral("min")] = lo_;
        o[QStringLiteral("max")] = hi_;
    }
    return o;
}

void AxisScaler::fromJson(const QJsonObject& o) {
    const AxisMode m = axisModeFromString(o.value(QStringLiteral("mode")).toString());
    if (m == AxisMode::Fixed) setFixed(o.value(QStringLiteral("min")).toDouble(0), o.value(QStringLiteral("max")).toDouble(1));
    else setMode(m);
}

} // namespace sma::ui
