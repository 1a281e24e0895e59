#include "app/gui/devices_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSerialPortInfo>
#include <QStackedWidget>
#include <QVBoxLayout>

#include <cmath>

namespace sma::gui {

namespace {
QWidget* withBrowse(QWidget* parent, QLineEdit* edit, const QString& title, const QString& filter, bool dir = false) {
    auto* w = new QWidget(parent);
    auto* l = new QHBoxLayout(w);
    l->setContentsMargins(0, 0, 0, 0);
    auto* b = new QPushButton(QObject::tr("Browse…"), w);
    l->addWidget(edit, 1);
    l->addWidget(b);
    QObject::connect(b, &QPushButton::clicked, edit, [edit, title, filter, dir] {
        const QString p = dir ? QFileDialog::getExistingDirectory(edit, title, edit->text())
                              : QFileDialog::getOpenFileName(edit, title, edit->text(), filter);
        if (!p.isEmpty()) {
            edit->setText(p);
            emit edit->editingFinished();
        }
    });
    return w;
}

QComboBox* portCombo(QWidget* parent) {
    auto* c = new QComboBox(parent);
    c->setEditable(true); // typed paths (a pty from socat or simavr is not listed)
    c->setInsertPolicy(QComboBox::NoInsert);
    c->setMinimumContentsLength(14);
    return c;
}
} // namespace

// The panel, top to bottom: the rig kind, its page (simulated / rig file / replay), the
// settings every rig shares, and the live status.
DevicesPanel::DevicesPanel(QWidget* parent) : QWidget(parent) {
    auto* lay = new QVBoxLayout(this);
    auto* top = new QFormLayout;
    kind_ = new QComboBox(this);
    kind_->addItem(tr("Simulated rig"), int(app::RigChoice::Kind::Simulated));
    kind_->addItem(tr("Arduino DAQ + supply (rig file)"), int(app::RigChoice::Kind::RigFile));
    kind_->addItem(tr("Replay a recording"), int(app::RigChoice::Kind::Replay));
    top->addRow(tr("Rig"), kind_);
    lay->addLayout(top);

    pages_ = new QStackedWidget(this);
    QWidget* sim = buildSimulatedPage();
    pages_->addWidget(sim);
    QPushButton* rescan = nullptr;
    pages_->addWidget(buildRigFilePage(rescan));
    QWidget* rp = buildReplayPage();
    for (auto* l : rp->findChildren<QLabel*>()) l->setWordWrap(true);
    for (auto* l : sim->findChildren<QLabel*>()) l->setWordWrap(true);
    pages_->addWidget(rp);
    lay->addWidget(pages_);
    connect(pages_, &QStackedWidget::currentChanged, this, &DevicesPanel::fitPage);
    fitPage(pages_->currentIndex());

    lay->addLayout(buildCommonSettings());
    lay->addWidget(buildStatusBox());
    lay->addStretch();

    connectChoiceSignals(rescan);
    refreshPorts();
}

// The simulated rig: what it is, and how its wire differs from the filter's set.
QWidget* DevicesPanel::buildSimulatedPage() {
    auto* sim = new QWidget(pages_);
    auto* sf = new QFormLayout(sim);
    auto* simNote = new QLabel(tr("The thesis rig in process: the plant simulator runs the filter's parameter set and "
                                  "bias system, analog drive ×4, R0 = 5 Ω, laser 25 mm/V, 10-bit ADC, 0.01 V channel "
                                  "noise. A real wire is never its model: set below how the simulated wire differs "
                                  "from the set, and watch which filter still follows the laser."), sim);
    simNote->setWordWrap(true);
    sf->addRow(simNote);
    // The ranges are validateDeviation's (core/model/wire_deviation.h), so a session or command
    // line value is never clamped here without notice.
    auto spin = [sim](double lo, double hi, double step, int decimals, double value, const QString& prefix,
                      const QString& suffix, const QString& tip) {
        auto* b = new QDoubleSpinBox(sim);
        b->setRange(lo, hi);
        b->setSingleStep(step);
        b->setDecimals(decimals);
        b->setValue(value);
        b->setPrefix(prefix);
        b->setSuffix(suffix);
        b->setToolTip(tip);
        return b;
    };
    wireH_ = spin(0.01, 10.0, 0.05, 3, 1.0, tr("×"), QString(), tr("the simulated wire's heat-transfer coefficient h against the set's"));
    wireCv_ = spin(0.01, 10.0, 0.05, 3, 1.0, tr("×"), QString(), tr("the simulated wire's heat capacity Cv against the set's"));
    wireDT_ = spin(-50.0, 50.0, 0.5, 2, 0.0, QString(), tr(" °C"), tr("shift of the simulated wire's As, Af, Ms, Mf against the set's"));
    wireRs_ = spin(0.0, 100.0, 0.05, 3, 0.0, tr("+"), tr(" Ω"), tr("extra series resistance of the simulated wire (leads, contacts)"));
    wireK_ = spin(0.01, 10.0, 0.01, 3, 1.0, tr("×"), QString(), tr("the simulated bias stiffness (spring Ks or beam EI) against the set's"));
    auto* wireBox = new QGroupBox(tr("Simulated wire vs. the filter's set"), sim);
    auto* wf = new QFormLayout(wireBox);
    wf->addRow(tr("h"), wireH_);
    wf->addRow(tr("Cv"), wireCv_);
    wf->addRow(tr("As…Mf"), wireDT_);
    wf->addRow(tr("Series R"), wireRs_);
    wf->addRow(tr("Stiffness"), wireK_);
    auto* matched = new QPushButton(tr("Matched (reset)"), wireBox);
    wf->addRow(QString(), matched);
    connect(matched, &QPushButton::clicked, this, [this] {
        for (auto [b, v] : {std::pair{wireH_, 1.0}, {wireCv_, 1.0}, {wireDT_, 0.0}, {wireRs_, 0.0}, {wireK_, 1.0}}) b->setValue(v);
    });
    sf->addRow(wireBox);
    return sim;
}

// A rig file (Arduino DAQ + supply), with the ports and baud that override it.
QWidget* DevicesPanel::buildRigFilePage(QPushButton*& rescan) {
    auto* hw = new QWidget(pages_);
    auto* hf = new QFormLayout(hw);
    rigFile_ = new QLineEdit(hw);
    rigFile_->setPlaceholderText(tr("resources/rigs/thesis-arduino.json"));
    hf->addRow(tr("Rig file"), withBrowse(hw, rigFile_, tr("Rig file"), tr("Rig files (*.json)")));
    daqPort_ = portCombo(hw);
    psuPort_ = portCombo(hw);
    rescan = new QPushButton(tr("Rescan"), hw);
    auto* portRow = new QWidget(hw);
    auto* pr = new QHBoxLayout(portRow);
    pr->setContentsMargins(0, 0, 0, 0);
    pr->addWidget(daqPort_, 1);
    pr->addWidget(rescan);
    hf->addRow(tr("DAQ port"), portRow);
    baud_ = new QComboBox(hw);
    baud_->setEditable(true);
    baud_->addItem(tr("rig file's"), 0);
    for (int b : {9600, 57600, 115200, 250000, 500000, 1000000}) baud_->addItem(QString::number(b), b);
    hf->addRow(tr("DAQ baud"), baud_);
    hf->addRow(tr("Supply port (SCPI)"), psuPort_);
    return hw;
}

// A recording replayed as a live rig.
QWidget* DevicesPanel::buildReplayPage() {
    auto* rp = new QWidget(pages_);
    auto* rf = new QFormLayout(rp);
    replayFile_ = new QLineEdit(rp);
    rf->addRow(tr("Recording"), withBrowse(rp, replayFile_, tr("Recording"), tr("Recordings (*.csv)")));
    rf->addRow(new QLabel(tr("Runs the chosen filter live on the recorded samples (×0.1…×100). For playback of "
                             "what was recorded (seek, step, loop) use File ▸ Open recording."), rp));
    return rp;
}

// A stacked widget keeps the height of its tallest page (a gap under the short simulated-rig
// page): only the page shown takes part in the layout.
void DevicesPanel::fitPage(int current) {
    for (int i = 0; i < pages_->count(); ++i) {
        pages_->widget(i)->setSizePolicy(QSizePolicy::Preferred,
                                         i == current ? QSizePolicy::Maximum : QSizePolicy::Ignored);
        pages_->widget(i)->updateGeometry();
    }
    pages_->setMaximumHeight(pages_->widget(current)->sizeHint().height());
    pages_->updateGeometry();
}

// Sample rate, speed and the session folder: the same for every rig.
QFormLayout* DevicesPanel::buildCommonSettings() {
    auto* common = new QFormLayout;
    speed_ = new QDoubleSpinBox(this);
    speed_->setRange(0.1, 1000);
    speed_->setValue(1.0);
    speed_->setPrefix(tr("×"));
    speed_->setToolTip(tr("Simulated rig: times real time. Replay: ×0.1…×100."));
    fast_ = new QCheckBox(tr("as fast as possible (simulated)"), this);
    rateHz_ = new QDoubleSpinBox(this);
    rateHz_->setRange(0, 10000);
    rateHz_->setDecimals(0);
    rateHz_->setSuffix(tr(" Hz"));
    rateHz_->setSpecialValueText(tr("rig file's"));
    rateHz_->setToolTip(tr("Sample rate; 0: the rig file's (100 Hz for the simulated rig)"));
    common->addRow(tr("Sample rate"), rateHz_);
    common->addRow(tr("Speed"), speed_);
    common->addRow(QString(), fast_);
    sessionDir_ = new QLineEdit(this);
    common->addRow(tr("Record into"), withBrowse(this, sessionDir_, tr("Session folder"), {}, true));
    return common;
}

// The live status, as the devices report it.
QGroupBox* DevicesPanel::buildStatusBox() {
    auto* status = new QGroupBox(tr("Status (as the devices report it)"), this);
    auto* st = new QFormLayout(status);
    // A value that grows during a run (the output line) goes below its label rather than widening the dock.
    st->setRowWrapPolicy(QFormLayout::WrapLongRows);
    state_ = new QLabel(tr("idle"), status);
    rate_ = new QLabel(QStringLiteral("–"), status);
    lost_ = new QLabel(QStringLiteral("0"), status);
    link_ = new QLabel(QStringLiteral("0"), status);
    watchdog_ = new QLabel(tr("ok"), status);
    output_ = new QLabel(QStringLiteral("–"), status);
    temp_ = new QLabel(QStringLiteral("–"), status);
    st->addRow(tr("State"), state_);
    st->addRow(tr("Sample rate"), rate_);
    st->addRow(tr("Lost samples"), lost_);
    st->addRow(tr("Checksum / malformed"), link_);
    st->addRow(tr("Watchdog"), watchdog_);
    st->addRow(tr("Output (requested → applied, measured V_T)"), output_);
    st->addRow(tr("Interlock temperature"), temp_);
    return status;
}

void DevicesPanel::connectChoiceSignals(QPushButton* rescan) {
    connect(kind_, &QComboBox::currentIndexChanged, this, [this](int i) {
        pages_->setCurrentIndex(i);
        emit choiceChanged();
    });
    connect(rescan, &QPushButton::clicked, this, &DevicesPanel::refreshPorts);
    for (QLineEdit* e : {rigFile_, replayFile_, sessionDir_})
        connect(e, &QLineEdit::editingFinished, this, &DevicesPanel::choiceChanged);
    connect(speed_, &QDoubleSpinBox::valueChanged, this, &DevicesPanel::choiceChanged);
    for (QDoubleSpinBox* b : {wireH_, wireCv_, wireDT_, wireRs_, wireK_})
        connect(b, &QDoubleSpinBox::valueChanged, this, &DevicesPanel::choiceChanged);
}

void DevicesPanel::refreshPorts() {
    for (QComboBox* c : {daqPort_, psuPort_}) {
        const QString typed = c->currentText();
        c->clear();
        c->addItem(QString()); // empty: the rig file's port
        for (const QSerialPortInfo& p : QSerialPortInfo::availablePorts()) {
            QString label = p.systemLocation();
            if (p.hasVendorIdentifier())
                label += QStringLiteral("  (%1:%2 %3)")
                             .arg(p.vendorIdentifier(), 4, 16, QLatin1Char('0'))
                             .arg(p.productIdentifier(), 4, 16, QLatin1Char('0'))
                             .arg(p.description());
            c->addItem(label, p.systemLocation());
        }
        c->setEditText(typed);
    }
}

app::RigChoice DevicesPanel::choice() const {
    app::RigChoice c;
    c.kind = app::RigChoice::Kind(kind_->currentData().toInt());
    c.rigFile = rigFile_->text().trimmed().toStdString();
    c.replayFile = replayFile_->text().trimmed().toStdString();
    auto port = [](const QComboBox* b) {
        const QString t = b->currentText().trimmed();
        return t.section(QLatin1Char(' '), 0, 0).toStdString(); // the path of a listed "path  (vid:pid ...)"
    };
    c.daqPort = port(daqPort_);
    c.psuPort = port(psuPort_);
    bool ok = false;
    const int baud = baud_->currentText().toInt(&ok);
    c.daqBaud = ok ? baud : 0;
    c.speed = speed_->value();
    c.rateHz = rateHz_->value();
    c.asFastAsPossible = fast_->isChecked();
    c.plantDeviation = {wireH_->value(), wireCv_->value(), wireDT_->value(), wireRs_->value(), wireK_->value()};
    return c;
}

void DevicesPanel::setChoice(const app::RigChoice& c) {
    kind_->setCurrentIndex(kind_->findData(int(c.kind)));
    rigFile_->setText(QString::fromStdString(c.rigFile));
    replayFile_->setText(QString::fromStdString(c.replayFile));
    daqPort_->setEditText(QString::fromStdString(c.daqPort));
    psuPort_->setEditText(QString::fromStdString(c.psuPort));
    if (c.daqBaud > 0) baud_->setEditText(QString::number(c.daqBaud));
    else baud_->setCurrentIndex(0);
    speed_->setValue(c.speed);
    rateHz_->setValue(c.rateHz);
    fast_->setChecked(c.asFastAsPossible);
    const ModelAdjust& d = c.plantDeviation;
    for (auto [b, v] : {std::pair{wireH_, d.hScale}, {wireCv_, d.cvScale}, {wireDT_, d.dTtr_C}, {wireRs_, d.Rseries_ohm},
                        {wireK_, d.stiffScale}})
        b->setValue(v);
}

QString DevicesPanel::sessionDir() const { return sessionDir_->text().trimmed(); }
void DevicesPanel::setSessionDir(const QString& dir) { sessionDir_->setText(dir); }

void DevicesPanel::setRunning(bool running) {
    for (QWidget* w : std::initializer_list<QWidget*>{kind_, pages_, speed_, rateHz_, fast_, sessionDir_}) w->setEnabled(!running);
}

void DevicesPanel::showState(const QString& state) { state_->setText(state); }

void DevicesPanel::showStats(const app::SessionStats& s) {
    rate_->setText(s.deviceRate_Hz > 0 ? tr("%1 Hz").arg(s.deviceRate_Hz, 0, 'f', 1) : QStringLiteral("–"));
    lost_->setText(QString::number(s.seqGaps + s.framesMissed));
    link_->setText(QStringLiteral("%1 / %2").arg(s.crcErrors).arg(s.malformed));
    QString out = tr("%1 → %2 V").arg(s.requested_V, 0, 'f', 2).arg(s.applied_V, 0, 'f', 2);
    if (std::isfinite(s.measuredVT_V)) out += tr(", %1 V").arg(s.measuredVT_V, 0, 'f', 2);
    if (s.limited) out += tr("  (limited by the rig)");
    if (s.mismatch) out = QStringLiteral("<b style='color:#d55e00'>%1 — MISMATCH</b>").arg(out);
    output_->setText(out);
    temp_->setText(std::isfinite(s.rigTemperature_C) ? tr("%1 °C").arg(s.rigTemperature_C, 0, 'f', 1) : QStringLiteral("–"));
}

void DevicesPanel::showFault(const dev::DeviceFault& f) {
    if (f.kind == dev::FaultKind::DeviceWatchdog)
        watchdog_->setText(QStringLiteral("<b style='color:#d55e00'>%1</b>").arg(tr("fired at %1 s").arg(f.t_s, 0, 'f', 2)));
    state_->setText(QStringLiteral("<span style='color:#d55e00'>%1</span>").arg(f.describe().toHtmlEscaped()));
}

QString DevicesPanel::statusText() const {
    return QStringList{state_->text(), rate_->text(), lost_->text(), link_->text(), watchdog_->text(), output_->text()}
        .join(QStringLiteral(" | "));
}

} // namespace sma::gui
