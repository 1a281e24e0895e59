// The firmware's float multiply, add and subtract (devices/firmware/sma_daq/fw_fastfloat.S, wrapped
// in front of avr-libc's) give avr-libc's results bit for bit: fw_float_check.elf runs both on
// 100 000 operand pairs per operation in simavr (random bit patterns, exponents about 1, close
// magnitudes, special values, the multiply's exponent range ends) and prints the mismatches and the
// cycles of each (docs/decisions.md 55). The one difference by design: an add whose exact result is
// a denormal gives a signed zero (counted as an underflow, not a mismatch); the EKF's numbers never
// come near 1e-38.
#include <gtest/gtest.h>

#include <QProcess>
#include <QRegularExpression>
#include <QString>

#include <cstdio>

namespace {

#if defined(SMA_FW_FLOAT_CHECK_ELF) && defined(SMA_SIMAVR_BIN)
TEST(FwFastFloat, MatchesAvrLibcBitForBitInSimavr) {
    QProcess sim;
    sim.setProcessChannelMode(QProcess::MergedChannels);
    sim.start(QStringLiteral(SMA_SIMAVR_BIN), {QStringLiteral("-m"), QStringLiteral("atmega328p"), QStringLiteral("-f"),
                                               QStringLiteral("16000000"), QStringLiteral(SMA_FW_FLOAT_CHECK_ELF)});
    ASSERT_TRUE(sim.waitForStarted(10000));
    ASSERT_TRUE(sim.waitForFinished(300000)) << "simavr did not stop";
    const QString out = QString::fromLocal8Bit(sim.readAll());
    ASSERT_TRUE(out.contains(QStringLiteral("FWFLOAT done"))) << out.toStdString();
    const QRegularExpression line(
        QStringLiteral("FWFLOAT (\\w+) n=(\\d+) mismatches=(\\d+) underflows=(\\d+) fast_cycles=(\\d+) libc_cycles=(\\d+)"));
    int ops = 0;
    for (auto it = line.globalMatch(out); it.hasNext();) {
        const auto m = it.next();
        ++ops;
        const std::string op = m.captured(1).toStdString();
        EXPECT_EQ(m.captured(2).toInt(), 100000) << op;
        EXPECT_EQ(m.captured(3).toInt(), 0) << op << ": " << out.toStdString();
        if (op == "mul") {
            EXPECT_EQ(m.captured(4).toInt(), 0) << "a product never underflows in the fast routine";
        }
        std::printf("%s: fast %s cycles, avr-libc %s cycles a call\n", op.c_str(), m.captured(5).toUtf8().constData(),
                    m.captured(6).toUtf8().constData());
    }
    EXPECT_EQ(ops, 3) << out.toStdString();
}
#else
TEST(FwFastFloat, MatchesAvrLibcBitForBitInSimavr) { GTEST_SKIP() << "no firmware build or no simavr binary"; }
#endif

} // namespace
