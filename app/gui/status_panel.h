#pragma once
// The status bar: device sample rate, lost samples, filter cost per step, NIS health, what the
// filter has learned about the wire, and where the run is recording with a button that opens
// the folder.
#include <QObject>
#include <QString>

#include <array>
#include <string>
#include <vector>

#include "app/session/session_stats.h"

class QLabel;
class QPushButton;
class QStatusBar;

namespace sma::gui {

class StatusPanel : public QObject {
    Q_OBJECT
public:
    explicit StatusPanel(QStatusBar* bar);
    void showStats(const app::SessionStats& s);
    void showRecording(const QString& csvPath, bool open);
    QString recordingText() const;
    QString healthText() const;
    QString learnedText() const;
    // "h ×0.90  Cv ×1.00  As…Mf +0.2 °C  R_s +0.010 Ω  K ×1.000  P(K off) 0.02" (selfsense),
    // "alpha1 0.0012  alpha2 -0.03" (others); empty without parameters. With sds (finite and
    // > 0), each value carries its ±1 sd: "h ×0.90±0.02".
    static QString learnedSummary(const std::vector<std::string>& names, const std::array<double, est::kMaxParams>& values,
                                  const std::array<double, est::kMaxParams>& sds = est::noParamValues());

private:
    QStatusBar* bar_;
    QLabel *rate_, *lost_, *cost_, *nis_, *learned_, *rec_;
    QPushButton* openFolder_;
    QString folder_;
};

} // namespace sma::gui
