// `smasense-cli evaluate` on the matched beam through the rig's chain: where selfsense loses to
// the open loop (docs/information-limits.md, "The beam's matched runs"; docs/decisions.md, 69).
#include <gtest/gtest.h>

#include <QDir>
#include <QStringList>
#include <QTemporaryDir>

#include <algorithm>
#include <cmath>
#include <vector>

#include "cli_process.h"
#include "io/recording_reader.h"

namespace {

struct OnsetSplit {
    double openLoopRmse = 0, restRmse = 0;  // the open loop over the run; selfsense without the first onset
    double worst = 0, openLoopAtWorst = 0;  // selfsense's largest error and the open loop's at that sample
};

// The first onset: from the start until the true displacement first reaches 60 % of its
// first-half maximum (scripts/first_onset_share.py, the same rule).
OnsetSplit splitAtFirstOnset(const sma::Recording& rec) {
    const std::vector<double>& truth = *rec.column("delta_true_mm");
    const std::vector<double>& self = *rec.column("delta_selfsense_mm");
    const std::vector<double>& open = *rec.column("delta_openloop_mm");
    const std::size_t n = truth.size();
    const double top = *std::max_element(truth.begin(), truth.begin() + static_cast<std::ptrdiff_t>(n / 2));
    std::size_t end = 0;
    while (end < n && truth[end] - truth[0] <= 0.6 * (top - truth[0])) ++end;
    OnsetSplit s;
    std::size_t worstAt = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const double es = self[i] - truth[i], eo = open[i] - truth[i];
        s.openLoopRmse += eo * eo;
        if (i >= end) s.restRmse += es * es;
        if (std::abs(es) > std::abs(self[worstAt] - truth[worstAt])) worstAt = i;
    }
    s.openLoopRmse = std::sqrt(s.openLoopRmse / double(n));
    s.restRmse = std::sqrt(s.restRmse / double(n));
    s.worst = std::abs(self[worstAt] - truth[worstAt]);
    s.openLoopAtWorst = std::abs(open[worstAt] - truth[worstAt]);
    return s;
}

} // namespace

TEST(CliEvaluate, OnAMatchedBeamSelfsenseLosesToTheOpenLoopOnlyAtTheFirstOnset) {
    // Seeds 1-3 of the thesis waveforms; 3 of these 9 runs miss "RMSE <= the open loop's + 0.02 mm"
    // (4 with N's prior at 0.1, before decision 72) with 95-99 % of their squared error in the first
    // onset, where the record cannot time the transformation (the exact Bayes estimate with the
    // same priors misses there too). Outside it selfsense keeps about half of that margin on every
    // run (measured: at most 0.0061 mm above the open loop), and the bare model has no onset error
    // of its own (the loss is the learned heat balance's timing, not the model): at selfsense's
    // worst sample it is off by at most 0.009 mm.
    QTemporaryDir dir;
    ASSERT_TRUE(dir.isValid());
    const sma::test::CliResult r = sma::test::runCli(
        {"evaluate", "--chain", "rig", "--system", "beam", "--plants", "matched", "--waveforms",
         "thesis-full,thesis-partial,thesis-decaying", "--seeds", "3", "--quiet", "--save-runs", dir.path()});
    ASSERT_EQ(r.code, 0) << r.err.toStdString();
    const QStringList runs = QDir(dir.path()).entryList({"*.csv"}, QDir::Files);
    ASSERT_EQ(runs.size(), 9);
    for (const QString& name : runs) {
        const OnsetSplit s = splitAtFirstOnset(sma::readRecording(dir.filePath(name).toStdString()));
        EXPECT_LE(s.restRmse, s.openLoopRmse + 0.01) << name.toStdString();
        EXPECT_LE(s.openLoopAtWorst, 0.03) << name.toStdString() << ", selfsense off by " << s.worst << " mm there";
        EXPECT_LE(s.worst, 1.2) << name.toStdString();
    }
}
