#include "widgets/editors/waveform_designer.h"

#include <QChartView>
#include <QComboBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QLineSeries>
#include <QPushButton>
#include <QValueAxis>
#include <QVBoxLayout>

#include <cmath>

#include "waveform/waveform_kinds.h"
#include "waveform/waveform_loader.h"
#include "widgets/editors/number_edit.h"
#include "widgets/editors/pwl_table.h"
#include "widgets/plot/chart_style.h"
#include "widgets/plot/plot_palette.h"

namespace sma::ui {

namespace wd = sma::waveform_detail;

namespace {
bool isTable(Waveform::Kind k) { return k == Waveform::Kind::Pwl || k == Waveform::Kind::Csv; }
} // namespace

// Top to bottom: the builtin / load / save row, the waveform's general fields, the shape's
// fields (or its table), the message line and the preview; then the first waveform.
WaveformDesigner::WaveformDesigner(QWidget* parent) : QWidget(parent) {
    auto* lay = new QVBoxLayout(this);
    QPushButton* load = nullptr;
    QPushButton* save = nullptr;
    lay->addLayout(buildFileRow(load, save));
    lay->addLayout(buildGeneralFields());
    QPushButton* browse = nullptr;
    lay->addWidget(buildShapeBox(browse));

    message_ = new QLabel(this);
    message_->setWordWrap(true);
    lay->addWidget(message_);

    buildPreview();
    lay->addWidget(preview_, 1);

    connectEditors(load, save, browse);
    setWaveform(builtinWaveform("thesis-full"));
}

QHBoxLayout* WaveformDesigner::buildFileRow(QPushButton*& load, QPushButton*& save) {
    auto* top = new QHBoxLayout;
    builtins_ = new QComboBox(this);
    builtins_->addItem(tr("Builtin profiles…"));
    for (const auto& n : builtinWaveformNames()) builtins_->addItem(QString::fromStdString(n));
    builtins_->setToolTip(tr("The thesis input profiles (docs/waveforms.md)"));
    load = new QPushButton(tr("Load…"), this);
    save = new QPushButton(tr("Save…"), this);
    top->addWidget(builtins_, 1);
    top->addWidget(load);
    top->addWidget(save);
    return top;
}

QFormLayout* WaveformDesigner::buildGeneralFields() {
    auto* form = new QFormLayout;
    name_ = new QLineEdit(this);
    description_ = new QLineEdit(this);
    type_ = new QComboBox(this);
    for (const auto& k : wd::kKinds) type_->addItem(QString::fromLatin1(k.name), int(k.kind));
    duration_ = new NumberEdit(60.0, this);
    vmax_ = new NumberEdit(10.0, this);
    vmax_->setToolTip(tr("Hard clamp of the output, 0…%1 V (the supply's range)").arg(kSupplyMax_V));
    across_ = new QComboBox(this);
    across_->addItem(tr("the wire (thesis convention)"), int(Waveform::Across::Wire));
    across_->addItem(tr("wire + R0 (the supply's set-point)"), int(Waveform::Across::WireR0));
    across_->setToolTip(tr("Across the wire, the rig sets its supply to V·(R + R0)/R from the measured R, so the "
                           "waveform moves the wire the same on every rig and in the simulation"));
    durationLabel_ = new QLabel(tr("Duration (s)"), this);
    form->addRow(tr("Name"), name_);
    form->addRow(tr("Description"), description_);
    form->addRow(tr("Type"), type_);
    form->addRow(durationLabel_, duration_);
    form->addRow(tr("Vmax clamp (V)"), vmax_);
    form->addRow(tr("Volts across"), across_);
    return form;
}

// The shape's parameters (labels set per kind by showKindFields), the CSV file row and the
// piecewise-linear table; browse is the CSV row's button.
QGroupBox* WaveformDesigner::buildShapeBox(QPushButton*& browse) {
    auto* fieldsBox = new QGroupBox(tr("Shape"), this);
    fieldForm_ = new QFormLayout(fieldsBox);
    for (std::size_t i = 0; i < fields_.size(); ++i) {
        fieldLabels_[i] = new QLabel(fieldsBox);
        fields_[i] = new NumberEdit(0.0, fieldsBox);
        fieldForm_->addRow(fieldLabels_[i], fields_[i]);
        connect(fields_[i], &QLineEdit::textEdited, this, &WaveformDesigner::onEdited);
    }
    csvRow_ = new QWidget(fieldsBox);
    auto* csvLay = new QHBoxLayout(csvRow_);
    csvLay->setContentsMargins(0, 0, 0, 0);
    csvFile_ = new QLineEdit(csvRow_);
    csvFile_->setPlaceholderText(tr("table.csv (t_s,V)"));
    browse = new QPushButton(tr("Browse…"), csvRow_);
    csvLay->addWidget(csvFile_, 1);
    csvLay->addWidget(browse);
    fieldForm_->addRow(tr("CSV file"), csvRow_);
    table_ = new PwlTable(fieldsBox);
    fieldForm_->addRow(table_);
    return fieldsBox;
}

// The preview chart: the waveform, its Vmax clamp and the rig's limit.
void WaveformDesigner::buildPreview() {
    preview_ = new QChartView(new QChart, this);
    prepareChartView(preview_);
    preview_->setMinimumHeight(150);
    QChart* c = preview_->chart();
    c->legend()->hide();
    px_ = new QValueAxis;
    py_ = new QValueAxis;
    px_->setTitleText(tr("t (s)"));
    py_->setTitleText(tr("V (V)"));
    c->addAxis(px_, Qt::AlignBottom);
    c->addAxis(py_, Qt::AlignLeft);
    curve_ = new QLineSeries;
    vmaxLine_ = new QLineSeries;
    rigLine_ = new QLineSeries;
    for (QLineSeries* s : {vmaxLine_, rigLine_, curve_}) {
        s->setUseOpenGL(false);
        c->addSeries(s);
        s->attachAxis(px_);
        s->attachAxis(py_);
    }
    curve_->setPen(QPen(seriesColor(colors::blue, false), 1.8));
    vmaxLine_->setPen(QPen(QColor(130, 130, 130), 1.0, Qt::DashLine));
    rigLine_->setPen(QPen(seriesColor(colors::vermillion, false), 1.0, Qt::DashLine));
    styleChart(c, PlotAppearance{});
}

void WaveformDesigner::connectEditors(QPushButton* load, QPushButton* save, QPushButton* browse) {
    connect(builtins_, &QComboBox::activated, this, [this](int i) {
        if (i > 0) loadBuiltin(builtins_->itemText(i));
        builtins_->setCurrentIndex(0);
    });
    connect(load, &QPushButton::clicked, this, [this] {
        const QString p = QFileDialog::getOpenFileName(this, tr("Load waveform"), baseDir_,
                                                       tr("Waveforms (*.json *.csv);;All files (*)"));
        QString err;
        if (!p.isEmpty() && !loadFile(p, &err)) message_->setText(QStringLiteral("<span style='color:#d55e00'>%1</span>").arg(err.toHtmlEscaped()));
    });
    connect(save, &QPushButton::clicked, this, [this] {
        const QString p = QFileDialog::getSaveFileName(this, tr("Save waveform"), name_->text() + QStringLiteral(".json"),
                                                       tr("Waveform JSON (*.json)"));
        QString err;
        if (!p.isEmpty() && !saveFile(p, &err)) message_->setText(QStringLiteral("<span style='color:#d55e00'>%1</span>").arg(err.toHtmlEscaped()));
    });
    connect(browse, &QPushButton::clicked, this, [this] {
        const QString p = QFileDialog::getOpenFileName(this, tr("CSV table"), baseDir_, tr("CSV (*.csv)"));
        if (!p.isEmpty()) {
            csvFile_->setText(p);
            onEdited();
        }
    });
    connect(type_, &QComboBox::currentIndexChanged, this, &WaveformDesigner::onTypeChanged);
    connect(across_, &QComboBox::currentIndexChanged, this, [this] {
        if (!filling_) onEdited();
    });
    for (QLineEdit* e : {name_, description_, static_cast<QLineEdit*>(duration_), static_cast<QLineEdit*>(vmax_), csvFile_})
        connect(e, &QLineEdit::textEdited, this, &WaveformDesigner::onEdited);
    connect(table_, &PwlTable::edited, this, &WaveformDesigner::onEdited);

}

void WaveformDesigner::showKindFields() {
    const auto kind = Waveform::Kind(type_->currentData().toInt());
    const wd::KindSpec& s = wd::spec(kind);
    for (int i = 0; i < int(fields_.size()); ++i) {
        const bool on = i < s.fieldCount;
        fieldLabels_[std::size_t(i)]->setVisible(on);
        fields_[std::size_t(i)]->setVisible(on);
        if (on) {
            const wd::FieldSpec& f = s.fields[std::size_t(i)];
            fieldLabels_[std::size_t(i)]->setText(QString::fromLatin1(f.name) + (f.required ? QString() : QStringLiteral(" (optional)")));
        }
    }
    csvRow_->setVisible(kind == Waveform::Kind::Csv);
    fieldForm_->setRowVisible(csvRow_, kind == Waveform::Kind::Csv);
    table_->setVisible(isTable(kind));
    table_->setReadOnly(kind == Waveform::Kind::Csv);
    duration_->setEnabled(kind != Waveform::Kind::Csv);
    durationLabel_->setText(kind == Waveform::Kind::Pwl ? tr("Duration (s, empty: last point)") : tr("Duration (s)"));
}

void WaveformDesigner::onTypeChanged() {
    showKindFields();
    if (filling_) return;
    // Fresh defaults for a new type, so the form is never a mix of two types.
    const auto kind = Waveform::Kind(type_->currentData().toInt());
    const wd::KindSpec& s = wd::spec(kind);
    for (int i = 0; i < s.fieldCount; ++i) fields_[std::size_t(i)]->setValue(s.fields[std::size_t(i)].defaultValue);
    if (kind == Waveform::Kind::Pwl && table_->rowCount() == 0) table_->setPoints({{0, 0}, {10, 5}, {20, 0}});
    onEdited();
}

json::Value WaveformDesigner::formJson() const {
    const auto kind = Waveform::Kind(type_->currentData().toInt());
    const wd::KindSpec& s = wd::spec(kind);
    json::Value v;
    v.set("type", s.name);
    if (!name_->text().isEmpty()) v.set("name", name_->text().toStdString());
    if (!description_->text().isEmpty()) v.set("description", description_->text().toStdString());
    if (kind != Waveform::Kind::Csv && !(kind == Waveform::Kind::Pwl && duration_->text().trimmed().isEmpty()))
        v.set("duration_s", duration_->value());
    v.set("Vmax_V", vmax_->value());
    v.set("across", toString(Waveform::Across(across_->currentData().toInt())));
    for (int i = 0; i < s.fieldCount; ++i) v.set(s.fields[std::size_t(i)].name, fields_[std::size_t(i)]->value());
    if (kind == Waveform::Kind::Pwl) {
        json::Array pts;
        for (auto [t, V] : table_->points()) pts.push_back(json::Array{t, V});
        v.set("points", std::move(pts));
    }
    if (kind == Waveform::Kind::Csv) v.set("file", csvFile_->text().toStdString());
    return v;
}

std::optional<Waveform> WaveformDesigner::waveform(QString* error) const {
    try {
        return Waveform::fromJson(formJson(), baseDir_.toStdString());
    } catch (const std::exception& e) {
        if (error) *error = QString::fromStdString(e.what());
        return std::nullopt;
    }
}

void WaveformDesigner::setWaveform(const Waveform& w) {
    filling_ = true;
    const int idx = type_->findData(int(w.kind()));
    type_->setCurrentIndex(idx);
    showKindFields();
    name_->setText(QString::fromStdString(w.name()));
    description_->setText(QString::fromStdString(w.description()));
    description_->setCursorPosition(0); // show the start of a long description, not its end
    duration_->setValue(w.duration_s());
    vmax_->setValue(w.vmax_V());
    across_->setCurrentIndex(across_->findData(int(w.across())));
    const auto params = w.parameters();
    for (std::size_t i = 0; i < fields_.size(); ++i)
        if (i < params.size()) fields_[i]->setValue(params[i].second);
    table_->setPoints(w.points());
    csvFile_->setText(QString::fromStdString(w.file()));
    filling_ = false;
    onEdited();
}

bool WaveformDesigner::setJson(const json::Value& v, QString* error, const QString& baseDir) {
    try {
        Waveform w = Waveform::fromJson(v, baseDir.toStdString());
        baseDir_ = baseDir;
        setWaveform(w);
        return true;
    } catch (const std::exception& e) {
        if (error) *error = QString::fromStdString(e.what());
        return false;
    }
}

bool WaveformDesigner::loadFile(const QString& path, QString* error) {
    try {
        Waveform w = loadWaveform(path.toStdString());
        baseDir_ = QFileInfo(path).absolutePath();
        setWaveform(w);
        return true;
    } catch (const std::exception& e) {
        if (error) *error = QString::fromStdString(e.what());
        return false;
    }
}

bool WaveformDesigner::saveFile(const QString& path, QString* error) const {
    QString err;
    auto w = waveform(&err);
    if (!w) {
        if (error) *error = err;
        return false;
    }
    try {
        json::writeFile(path.toStdString(), w->toJson());
        return true;
    } catch (const std::exception& e) {
        if (error) *error = QString::fromStdString(e.what());
        return false;
    }
}

void WaveformDesigner::loadBuiltin(const QString& name) {
    try {
        baseDir_.clear();
        setWaveform(builtinWaveform(name.toStdString()));
    } catch (const std::exception& e) {
        message_->setText(QString::fromStdString(e.what()));
    }
}

void WaveformDesigner::setRigLimit(double maxV) {
    rigLimit_ = maxV;
    onEdited();
}

void WaveformDesigner::onEdited() {
    if (filling_) return;
    QString err;
    auto w = waveform(&err);
    error_ = w ? QString() : err;
    warning_.clear();
    if (w) {
        updatePreview(*w);
        double peak = 0;
        for (auto [t, V] : w->sample(std::max(w->duration_s() / 4000.0, 1e-3))) peak = std::max(peak, V);
        if (std::isfinite(rigLimit_) && peak > rigLimit_ + 1e-9)
            warning_ = tr("Peak %1 V is above the rig's limit of %2 V: the rig will clamp the output there.")
                           .arg(peak, 0, 'f', 2).arg(rigLimit_, 0, 'f', 2);
        message_->setText(warning_.isEmpty()
                              ? tr("%1: %2 s, peak %3 V").arg(QString::fromStdString(w->type())).arg(w->duration_s()).arg(peak, 0, 'f', 2)
                              : QStringLiteral("<span style='color:#e69f00'>%1</span>").arg(warning_.toHtmlEscaped()));
        emit waveformChanged();
    } else {
        message_->setText(QStringLiteral("<span style='color:#d55e00'>%1</span>").arg(err.toHtmlEscaped()));
    }
}

void WaveformDesigner::updatePreview(const Waveform& w) {
    const double d = std::max(w.duration_s(), 1e-3);
    QList<QPointF> pts;
    for (auto [t, V] : w.sample(d / 2000.0)) pts.append(QPointF(t, V));
    curve_->replace(pts);
    vmaxLine_->replace({QPointF(0, w.vmax_V()), QPointF(d, w.vmax_V())});
    if (std::isfinite(rigLimit_)) rigLine_->replace({QPointF(0, rigLimit_), QPointF(d, rigLimit_)});
    else rigLine_->clear();
    double top = w.vmax_V();
    if (std::isfinite(rigLimit_)) top = std::max(top, rigLimit_);
    setNiceRange(px_, 0, d, 6);
    setNiceRange(py_, 0, top * 1.08 + 0.1, 5);
}

void WaveformDesigner::setAppearance(const PlotAppearance& a) {
    styleChart(preview_->chart(), a);
    applyRenderHints(preview_, a);
    curve_->setPen(QPen(seriesColor(colors::blue, a.dark), 1.8));
    rigLine_->setPen(QPen(seriesColor(colors::vermillion, a.dark), 1.0, Qt::DashLine));
}

} // namespace sma::ui
