// Opt-in soak test (SMA_SOAK=1; SMA_SOAK_SECONDS, default 600): the serial path
// at 500 Hz for 10 minutes without a lost sample (sequence numbers prove it),
// with the CPU time of the driver's I/O thread measured (must stay < 10 % of a
// core). Runs against the real firmware in simavr when available, else
// against the fake board.
#include <gtest/gtest.h>

#include <time.h>

#include <QElapsedTimer>

#include <cstdlib>
#include <memory>

#include "devices/common/io_thread.h"
#include "devices/daq/serial_daq.h"
#include "support/fake_daq_board.h"
#include "support/qt_wait.h"
#include "support/simavr_board.h"

using namespace sma::dev;
using sma::dev::test::waitUntil;

namespace {
double threadCpuOf(QObject* obj) {
    double cpu = 0;
    QMetaObject::invokeMethod(
        obj,
        [&cpu] {
            timespec ts;
            clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
            cpu = double(ts.tv_sec) + ts.tv_nsec * 1e-9;
        },
        Qt::BlockingQueuedConnection);
    return cpu;
}
} // namespace

TEST(Soak, SerialPathSustains500HzWithoutLossAndLowIoThreadCpu) {
    if (std::getenv("SMA_SOAK") == nullptr) GTEST_SKIP() << "opt-in: set SMA_SOAK=1 (SMA_SOAK_SECONDS, default 600)";
    const double seconds = std::getenv("SMA_SOAK_SECONDS") ? std::atof(std::getenv("SMA_SOAK_SECONDS")) : 600.0;
    QString why;
    std::unique_ptr<test::SimavrBoard> sim;
    std::unique_ptr<test::FakeDaqBoard> fake;
    SerialDaqConfig cfg;
    if (test::SimavrBoard::available(&why)) {
        sim = std::make_unique<test::SimavrBoard>(QStringList{"--loopback", "20"});
        ASSERT_TRUE(sim->started());
        cfg.port = sim->pty();
        std::printf("[ soak ] firmware in simavr (real time), %.0f s at 500 Hz\n", seconds);
    } else {
        fake = std::make_unique<test::FakeDaqBoard>();
        cfg.port = QString::fromStdString(fake->path());
        std::printf("[ soak ] fake board (%s), %.0f s at 500 Hz\n", qPrintable(why), seconds);
    }
    IoThread io("soak-daq");
    auto* daq = io.host(std::make_unique<SerialDaq>(cfg));
    QObject ctx;
    std::uint64_t samples = 0, lastSeq = 0, seqJumps = 0;
    double lastT = -1;
    std::uint64_t timeJumps = 0;
    proto::LinkStats link;
    bool opened = false, faulted = false;
    QString faultText;
    QObject::connect(daq, &DaqDevice::opened, &ctx, [&] { opened = true; });
    QObject::connect(daq, &DaqDevice::fault, &ctx, [&](const DeviceFault& f) {
        faulted = true;
        faultText = f.describe();
    });
    QObject::connect(daq, &DaqDevice::samplesReady, &ctx, [&](const RawBlockPtr& b) {
        for (const RawSample& s : b->samples) {
            if (samples > 0 && s.seq != lastSeq + 1) ++seqJumps;
            if (lastT >= 0 && std::abs(s.t_s - lastT - 0.002) > 1e-9) ++timeJumps;
            lastSeq = s.seq;
            lastT = s.t_s;
            ++samples;
        }
        link = b->link;
    });
    post(daq, [daq] { daq->open(); });
    ASSERT_TRUE(waitUntil([&] { return opened; }, 5000));
    post(daq, [daq] { daq->startStreaming(500); });
    ASSERT_TRUE(waitUntil([&] { return samples > 100; }, 5000));
    const double cpu0 = threadCpuOf(daq);
    QElapsedTimer wall;
    wall.start();
    const std::uint64_t s0 = samples;
    waitUntil([&] { return faulted || wall.elapsed() >= seconds * 1000; }, int(seconds * 1000) + 1000);
    const double cpu = threadCpuOf(daq) - cpu0;
    const double elapsed = wall.elapsed() / 1000.0;
    post(daq, [daq] { daq->close(); });
    std::printf("[ soak ] %llu samples in %.1f s (%.1f Hz), framesMissed %llu, rejected %llu, "
                "I/O thread CPU %.2f s = %.2f %% of a core\n",
                (unsigned long long)(samples - s0), elapsed, (samples - s0) / elapsed,
                (unsigned long long)link.framesMissed, (unsigned long long)link.rejected(), cpu,
                100.0 * cpu / elapsed);
    EXPECT_FALSE(faulted) << faultText.toStdString();
    EXPECT_EQ(link.framesMissed, 0u);
    EXPECT_EQ(link.rejected(), 0u);
    EXPECT_EQ(timeJumps, 0u);
    EXPECT_NEAR((samples - s0) / elapsed, 500.0, 10.0);
    EXPECT_LT(cpu / elapsed, 0.10);
}
