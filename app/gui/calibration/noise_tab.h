#pragma once
// Measurement noise (thesis 4.3.3a): a recording with a known resistor in place of the wire,
// its nominal value -> bias, variance, n and a histogram (cal::calibrateNoise). The variance is
// the measurement variance r of the filters: "Use as filter r" emits it for the filter panel.
#include <QWidget>

#include <optional>

#include "calibration/noise_calibration.h"
#include "widgets/plot/plot_palette.h"

class QComboBox;
class QLabel;
class QPushButton;
class QSpinBox;

namespace sma::ui {
class NumberEdit;
}

namespace sma::gui {

class CalibrationChart;
class StatusMessage;

class NoiseTab : public QWidget {
    Q_OBJECT
public:
    explicit NoiseTab(QWidget* parent = nullptr);

    bool openRecording(const QString& path);  // reads it and calculates
    void setNominal(double ohm);
    bool calculate();
    void useAsFilterR();  // emits measurementVarianceChosen(result()->r_ohm2)

    const std::optional<cal::NoiseCalibration>& result() const { return result_; }
    QString resultText() const;
    StatusMessage* message() const { return msg_; }
    CalibrationChart* histogram() const { return chart_; }
    void setAppearance(const ui::PlotAppearance& a);

signals:
    void measurementVarianceChosen(double r_ohm2);

private:
    void plot();

    QLabel *file_, *summary_;
    ui::NumberEdit *nominal_, *r0_;
    QComboBox* channel_;
    QSpinBox* bins_;
    QPushButton *calc_, *use_;
    StatusMessage* msg_;
    CalibrationChart* chart_;
    QString path_;
    std::optional<Recording> rec_;
    std::optional<cal::NoiseCalibration> result_;
};

} // namespace sma::gui
