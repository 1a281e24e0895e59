#pragma once
// The waveform designer: every waveform type of core (waveform_kinds.h drives the form, so
// a new type or field appears here without code), name, description, duration, the Vmax
// clamp, the builtin thesis profiles, JSON load/save, an editable point table for pwl (and
// the table of a csv), and a live preview of V(t) after the clamp. A waveform that does not
// validate shows core's message (which names the field) and is never handed out; one that
// goes beyond the rig's voltage limit is flagged (the rig would clamp it).
#include <QWidget>

#include <array>
#include <optional>

#include "json/json_value.h"
#include "waveform/waveform.h"
#include "widgets/plot/plot_palette.h"

class QComboBox;
class QLabel;
class QLineEdit;
class QLineSeries;
class QChartView;
class QStackedWidget;
class QValueAxis;
class QFormLayout;
class QGroupBox;
class QHBoxLayout;
class QPushButton;

namespace sma::ui {

class NumberEdit;
class PwlTable;

class WaveformDesigner : public QWidget {
    Q_OBJECT
public:
    explicit WaveformDesigner(QWidget* parent = nullptr);

    void setWaveform(const Waveform& w);
    // Fills the form from a waveform description; false (and *error) if it does not validate.
    bool setJson(const json::Value& v, QString* error = nullptr, const QString& baseDir = {});
    // What the form says (not validated).
    json::Value formJson() const;
    // The validated waveform, or nullopt with *error = core's message.
    std::optional<Waveform> waveform(QString* error = nullptr) const;
    QString error() const { return error_; }
    QString warning() const { return warning_; }

    bool loadFile(const QString& path, QString* error = nullptr);
    bool saveFile(const QString& path, QString* error = nullptr) const;
    void loadBuiltin(const QString& name);

    // The rig's maximum drive voltage (NaN: no rig limit known).
    void setRigLimit(double maxV);
    // Light/dark look of the preview chart (the app's theme).
    void setAppearance(const ui::PlotAppearance& a);

signals:
    void waveformChanged(); // after every edit that yields a valid waveform

private:
    QHBoxLayout* buildFileRow(QPushButton*& load, QPushButton*& save);
    QFormLayout* buildGeneralFields();
    QGroupBox* buildShapeBox(QPushButton*& browse);
    void buildPreview();
    void connectEditors(QPushButton* load, QPushButton* save, QPushButton* browse);
    void onTypeChanged();
    void onEdited();
    void updatePreview(const Waveform& w);
    void showKindFields();

    QComboBox* builtins_;
    QLineEdit* name_;
    QLineEdit* description_;
    QComboBox* type_;
    QComboBox* across_;  // what the volts are across: the wire (thesis, builtins) or wire + R0
    NumberEdit* duration_;
    NumberEdit* vmax_;
    QFormLayout* fieldForm_;
    std::array<QLabel*, 5> fieldLabels_{};
    std::array<NumberEdit*, 5> fields_{};
    PwlTable* table_;
    QLineEdit* csvFile_;
    QWidget* csvRow_;
    QLabel* durationLabel_;
    QLabel* message_;
    QChartView* preview_;
    QLineSeries* curve_;
    QLineSeries* vmaxLine_;
    QLineSeries* rigLine_;
    QValueAxis *px_, *py_;
    QString baseDir_;
    QString error_, warning_;
    double rigLimit_ = NAN;
    bool filling_ = false;
};

} // namespace sma::ui
