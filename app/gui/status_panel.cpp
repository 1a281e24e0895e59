#include "app/gui/status_panel.h"

#include <QDesktopServices>
#include <QFileInfo>
#include <QLabel>
#include <QStringList>
#include <QPushButton>
#include <QStatusBar>
#include <QUrl>

#include <cmath>

namespace sma::gui {

StatusPanel::StatusPanel(QStatusBar* bar) : QObject(bar), bar_(bar) {
    auto label = [bar](const QString& tip) {
        auto* l = new QLabel(QStringLiteral("–"), bar);
        l->setToolTip(tip);
        l->setContentsMargins(6, 0, 6, 0);
        bar->addPermanentWidget(l);
        return l;
    };
    rate_ = label(tr("Sample rate from the device's own clock"));
    lost_ = label(tr("Samples lost between the device and the filter (sequence numbers) and on the link"));
    cost_ = label(tr("Wall time of one filter step"));
    nis_ = label(tr("Normalized innovation squared, mean over the last 200 samples, against its 95 % chi-square bounds"));
    nis_->setMinimumWidth(nis_->fontMetrics().horizontalAdvance(QStringLiteral("NIS unknown (0.000e+00)")) + 16);
    learned_ = label(tr("What the filter has learned about the wire so far: selfsense's estimates of the h and Cv "
                        "scales, the shift of As…Mf, the series resistance and the stiffness scale against the "
                        "parameter set, each with ±1 standard deviation of the filter's belief, and the probability "
                        "that the stiffness is off (docs/selfsense-estimator.md)"));
    learned_->setText(QString());
    rec_ = label(tr("The recording of this run"));
    openFolder_ = new QPushButton(tr("Open folder"), bar);
    openFolder_->setEnabled(false);
    bar->addPermanentWidget(openFolder_);
    connect(openFolder_, &QPushButton::clicked, this, [this] {
        if (!folder_.isEmpty()) QDesktopServices::openUrl(QUrl::fromLocalFile(folder_));
    });
    rec_->setText(tr("not recording"));
}

void StatusPanel::showStats(const app::SessionStats& s) {
    rate_->setText(s.deviceRate_Hz > 0 ? tr("%1 Hz").arg(s.deviceRate_Hz, 0, 'f', 1) : tr("– Hz"));
    const auto lost = s.seqGaps + s.framesMissed;
    lost_->setText(lost ? QStringLiteral("<b style='color:#d55e00'>%1</b>").arg(tr("%1 lost").arg(lost)) : tr("0 lost"));
    cost_->setText(s.us_per_step > 0 ? tr("filter %1 µs/step").arg(s.us_per_step, 0, 'f', 1) : tr("filter –"));
    const QString color = s.nis == app::NisHealth::Ok ? QStringLiteral("#009e73")
                          : s.nis == app::NisHealth::Unknown ? QStringLiteral("gray")
                                                             : QStringLiteral("#d55e00");
    QString text = tr("NIS %1").arg(QString::fromLatin1(app::toString(s.nis)));
    if (std::isfinite(s.nisMean)) text += tr(" (%1)").arg(s.nisMean, 0, 'g', 3);
    nis_->setText(QStringLiteral("<b style='color:%1'>%2</b>").arg(color, text));
    learned_->setText(learnedSummary(s.parameterNames, s.parameters, s.parameterSds));
}

QString StatusPanel::learnedSummary(const std::vector<std::string>& names, const std::array<double, est::kMaxParams>& v,
                                    const std::array<double, est::kMaxParams>& sd) {
    QStringList parts;
    for (std::size_t k = 0; k < names.size() && k < v.size(); ++k) {
        const std::string& n = names[k];
        const double x = v[k];
        if (!std::isfinite(x)) continue;
        // "±sd" in the value's own precision, only where the filter has one.
        const auto pm = [&](int decimals) {
            return std::isfinite(sd[k]) && sd[k] > 0 ? QStringLiteral("±%1").arg(sd[k], 0, 'f', decimals) : QString();
        };
        const QString sign = x >= 0 ? QStringLiteral("+") : QString();
        if (n == "h_scale") parts << tr("h ×%1%2").arg(x, 0, 'f', 2).arg(pm(2));
        else if (n == "cv_scale") parts << tr("Cv ×%1%2").arg(x, 0, 'f', 2).arg(pm(2));
        else if (n == "dTtr_C") parts << tr("As…Mf %1%2%3 °C").arg(sign).arg(x, 0, 'f', 1).arg(pm(1));
        else if (n == "Rs_ohm") parts << tr("R_s %1%2%3 Ω").arg(sign).arg(x, 0, 'f', 3).arg(pm(3));
        else if (n == "Ks_scale") parts << tr("K ×%1%2").arg(x, 0, 'f', 3).arg(pm(3));
        else if (n == "p_Ks_free") parts << tr("P(K off) %1").arg(x, 0, 'f', 2);
        else if (n == "dsigma0_MPa") parts << tr("σ0 %1%2%3 MPa").arg(sign).arg(x, 0, 'f', 1).arg(pm(1));
        else parts << QStringLiteral("%1 %2%3").arg(QString::fromStdString(n)).arg(x, 0, 'g', 3)
                          .arg(std::isfinite(sd[k]) && sd[k] > 0 ? QStringLiteral("±%1").arg(sd[k], 0, 'g', 2) : QString());
    }
    return parts.isEmpty() ? QString() : tr("learned: %1").arg(parts.join(QStringLiteral("  ")));
}

QString StatusPanel::learnedText() const { return learned_->text(); }

void StatusPanel::showRecording(const QString& csvPath, bool open) {
    folder_ = csvPath.isEmpty() ? QString() : QFileInfo(csvPath).absolutePath();
    rec_->setText(csvPath.isEmpty() ? tr("not recording")
                                    : (open ? tr("● rec: %1") : tr("saved: %1")).arg(csvPath));
    rec_->setStyleSheet(open ? QStringLiteral("color:#d55e00") : QString());
    openFolder_->setEnabled(!folder_.isEmpty());
}

QString StatusPanel::recordingText() const { return rec_->text(); }
QString StatusPanel::healthText() const { return nis_->text(); }

} // namespace sma::gui
