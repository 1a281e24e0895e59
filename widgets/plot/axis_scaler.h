#pragma once
// How one value axis follows the data: autoscale to what is visible, expand-only (grows to
// hold everything seen since the last reset, so a live trace does not jump around), or a
// fixed range the operator set. Pure logic, so the rules are tested without a chart.
#include <QJsonObject>
#include <QString>

namespace sma::ui {

enum class AxisMode { Auto, ExpandOnly, Fixed };
QString toString(AxisMode m);
AxisMode axisModeFromString(const QString& s); // unknown: Auto

class AxisScaler {
public:
    AxisMode mode() const { return mode_; }
    void setMode(AxisMode m);                 // also forgets what expand-only had collected
    void setFixed(double lo, double hi);      // mode Fixed with that range
    void reset() { haveSeen_ = false; }       // expand-only starts over (new run)

    // The axis range for data spanning [lo, hi] (NaN: no data); padded by 5 % so traces do
    // not touch the frame, and never empty.
    void update(double dataLo, double dataHi);
    double lo() const { return lo_; }
    double hi() const { return hi_; }

    QJsonObject toJson() const;
    void fromJson(const QJsonObject& o);

private:
    AxisMode mode_ = AxisMode::Auto;
    double lo_ = 0.0, hi_ = 1.0;
    bool haveSeen_ = false;
    double seenLo_ = 0.0, seenHi_ = 0.0;
};

} // namespace sma::ui
