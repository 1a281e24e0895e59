#include "app/gui/column_plotter.h"

#include <QComboBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QStackedWidget>

#include <cmath>

#include "io/recording_reader.h"
#include "widgets/plot/sample_table.h"
#include "widgets/plot/time_series_plot.h"
#include "widgets/plot/xy_plot.h"

namespace sma::gui {

namespace {
namespace c = ui::colors;
constexpr int kSlotColor[2] = {c::blue, c::vermillion};
const QString kTime = QStringLiteral("t_s");
} // namespace

ColumnPlotter::ColumnPlotter(QWidget* parent) : QWidget(parent) {
    x_ = new QComboBox(this);
    y_ = new QComboBox(this);
    for (QComboBox* b : {x_, y_}) {
        b->setSizeAdjustPolicy(QComboBox::AdjustToContents);
        b->setMinimumContentsLength(14);
    }
    auto* overlay = new QPushButton(tr("Overlay a recording…"), this);
    auto* clear = new QPushButton(tr("Remove overlay"), this);
    overlayLabel_ = new QLabel(this);
    overlayLabel_->setStyleSheet(QStringLiteral("color: gray"));
    auto* row = new QHBoxLayout;
    row->addWidget(new QLabel(tr("y"), this));
    row->addWidget(y_);
    row->addWidget(new QLabel(tr("against"), this));
    row->addWidget(x_);
    row->addSpacing(12);
    row->addWidget(overlay);
    row->addWidget(clear);
    row->addWidget(overlayLabel_, 1);
    stack_ = new QStackedWidget(this);
    auto* timePage = new QWidget(stack_);
    auto* xyPage = new QWidget(stack_);
    timeHost_ = new QVBoxLayout(timePage);
    xyHost_ = new QVBoxLayout(xyPage);
    for (QVBoxLayout* l : {timeHost_, xyHost_}) l->setContentsMargins(0, 0, 0, 0);
    stack_->addWidget(timePage);
    stack_->addWidget(xyPage);
    auto* lay = new QVBoxLayout(this);
    lay->addLayout(row);
    lay->addWidget(stack_, 1);

    connect(x_, &QComboBox::currentTextChanged, this, &ColumnPlotter::replot);
    connect(y_, &QComboBox::currentTextChanged, this, &ColumnPlotter::replot);
    connect(overlay, &QPushButton::clicked, this, [this] {
        const QString p = QFileDialog::getOpenFileName(this, tr("Recording to overlay"), lastDir_, tr("Recordings (*.csv)"));
        QString err;
        if (!p.isEmpty() && !openOverlay(p, &err)) emit message(err);
    });
    connect(clear, &QPushButton::clicked, this, [this] { setRecording(1, nullptr, QString()); });
    replot();
}

ColumnPlotter::~ColumnPlotter() = default;

void ColumnPlotter::setRecording(int slot, const app::RecordingPtr& rec, const QString& label) {
    if (slot < 0 || slot > 1) return;
    recs_[std::size_t(slot)] = rec;
    labels_[std::size_t(slot)] = rec ? label : QString();
    if (slot == 0 && rec) lastDir_ = QFileInfo(QString::fromStdString(rec->source)).absolutePath();
    overlayLabel_->setText(recs_[1] ? tr("overlaid: %1").arg(labels_[1]) : QString());
    fillCombos();
    replot();
}

bool ColumnPlotter::openOverlay(const QString& path, QString* error) {
    try {
        setRecording(1, std::make_shared<const Recording>(readRecording(path.toStdString())), QFileInfo(path).fileName());
        return true;
    } catch (const std::exception& e) {
        if (error) *error = QString::fromStdString(e.what());
        return false;
    }
}

QStringList ColumnPlotter::columns() const {
    QStringList names;
    for (const auto& r : recs_)
        if (r)
            for (const auto& n : r->columns)
                if (const QString q = QString::fromStdString(n); !names.contains(q)) names << q;
    return names;
}

void ColumnPlotter::fillCombos() {
    const QString x = x_->currentText(), y = y_->currentText();
    const QStringList names = columns();
    {
        const QSignalBlocker bx(x_), by(y_);
        x_->clear();
        y_->clear();
        x_->addItems(names);
        for (const QString& n : names)
            if (n != kTime) y_->addItem(n);
        x_->setCurrentIndex(std::max(0, int(names.indexOf(names.contains(x) ? x : kTime))));
        const int yi = y_->findText(y.isEmpty() ? QStringLiteral("delta_meas_mm") : y);
        y_->setCurrentIndex(std::max(0, yi));
    }
}

bool ColumnPlotter::plot(const QString& x, const QString& y) {
    const int xi = x_->findText(x), yi = y_->findText(y);
    if (xi < 0 || yi < 0) return false;
    {
        const QSignalBlocker bx(x_), by(y_);
        x_->setCurrentIndex(xi);
        y_->setCurrentIndex(yi);
    }
    replot();
    return true;
}

bool ColumnPlotter::againstTime() const { return x_->currentText() == kTime || x_->currentText().isEmpty(); }

qsizetype ColumnPlotter::pointsDrawn() const {
    if (againstTime()) return time_ ? time_->pointsDrawn() : 0;
    return xy_ ? xy_->pointsDrawn() : 0;
}

void ColumnPlotter::replot() {
    // Fresh plots for each choice (the plots have no "remove series").
    delete time_;
    delete xy_;
    tables_.clear();
    const QString xName = x_->currentText(), yName = y_->currentText();
    const bool vsTime = againstTime();
    time_ = new ui::TimeSeriesPlot(yName, yName, QString(), stack_->widget(0));
    time_->setTimeWindow(0);
    xy_ = new ui::XyPlot(tr("%1 against %2").arg(yName, xName), xName, yName, stack_->widget(1));
    timeHost_->addWidget(time_);
    xyHost_->addWidget(xy_);
    for (std::size_t s = 0; s < recs_.size(); ++s) {
        const auto& r = recs_[s];
        if (!r || yName.isEmpty()) continue;
        const auto* t = r->column("t_s");
        const auto* xs = r->column(xName.toStdString());
        const auto* ys = r->column(yName.toStdString());
        if (!t || !ys || (!vsTime && !xs)) continue; // this recording lacks the column
        auto table = std::make_unique<ui::SampleTable>(std::vector<std::string>{"x", "y"}, ui::Retention::keepAll());
        double last = -INFINITY;
        for (std::size_t i = 0; i < r->rows(); ++i) {
            if (!((*t)[i] >= last)) continue; // the table needs time in order
            last = (*t)[i];
            const double v[] = {xs ? (*xs)[i] : NAN, (*ys)[i]};
            table->append(last, v);
        }
        const QString name = labels_[s];
        if (vsTime) time_->addSeries({name, table.get(), 1, kSlotColor[s]});
        else xy_->addSeries({name, table.get(), 0, 1, kSlotColor[s], ui::XyStyle::Points});
        tables_.push_back(std::move(table));
    }
    time_->setAppearance(look_);
    xy_->setAppearance(look_);
    stack_->setCurrentIndex(vsTime ? 0 : 1);
    time_->refresh();
    xy_->refresh();
}

void ColumnPlotter::refresh() {
    if (!isVisible()) return;
    if (time_) time_->refresh();
    if (xy_) xy_->refresh();
}

void ColumnPlotter::setAppearance(const ui::PlotAppearance& a) {
    look_ = a;
    if (time_) time_->setAppearance(a);
    if (xy_) xy_->setAppearance(a);
}

} // namespace sma::gui
