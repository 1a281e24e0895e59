// The desktop DAQ driver against a fake board on a pty: handshake, streaming,
// commands, and every way a link can go wrong (issue 5 §3, §7).
#include <gtest/gtest.h>

#include <time.h>


#include "devices/common/io_thread.h"
#include "devices/daq/serial_daq.h"
#include "devices/protocol/daq_messages.h"
#include "support/fake_daq_board.h"
#include "support/qt_wait.h"

using namespace sma::dev;
using sma::dev::test::FakeDaqBoard;
using sma::dev::test::spin;
using sma::dev::test::waitUntil;

namespace {

SerialDaqConfig configFor(const FakeDaqBoard& b) {
    SerialDaqConfig c;
    c.port = QString::fromStdString(b.path());
    return c;
}

struct Recorder {
    std::vector<DeviceFault> faults;
    std::vector<RawSample> samples;
    std::vector<std::pair<double, bool>> outputs;
    std::optional<DaqInfo> info;
    int closed = 0;
    double rate = 0;
    proto::LinkStats link;
    QObject context; // the connections die with the recorder
    explicit Recorder(DaqDevice* d) {
        QObject::connect(d, &DaqDevice::fault, &context, [this](const DeviceFault& f) { faults.push_back(f); });
        QObject::connect(d, &DaqDevice::opened, &context, [this](const DaqInfo& i) { info = i; });
        QObject::connect(d, &DaqDevice::closed, &context, [this] { ++closed; });
        QObject::connect(d, &DaqDevice::streamingStarted, &context, [this](double r) { rate = r; });
        QObject::connect(d, &DaqDevice::outputApplied,
                         &context, [this](double f, bool c) { outputs.emplace_back(f, c); });
        QObject::connect(d, &DaqDevice::samplesReady, &context, [this](const RawBlockPtr& b) {
            samples.insert(samples.end(), b->samples.begin(), b->samples.end());
            link = b->link;
        });
    }
    bool hasFault(FaultKind k) const {
        for (auto& f : faults)
            if (f.kind == k) return true;
        return false;
    }
};

double threadCpu_s() {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return double(ts.tv_sec) + ts.tv_nsec * 1e-9;
}

bool openAndStream(SerialDaq& daq, Recorder& rec, double rate = 100) {
    daq.open();
    if (!waitUntil([&] { return rec.info.has_value(); }, 3000)) return false;
    daq.startStreaming(rate);
    return waitUntil([&] { return rec.samples.size() >= 5; }, 2000);
}

} // namespace

TEST(SerialDaq, HandshakesAfterTheBootBanner) {
    FakeDaqBoard board;
    SerialDaq daq(configFor(board));
    Recorder rec(&daq);
    daq.open();
    ASSERT_TRUE(waitUntil([&] { return rec.info.has_value(); }, 3000));
    EXPECT_EQ(daq.state(), SerialDaq::State::Ready);
    EXPECT_EQ(rec.info->port, QString::fromStdString(board.path()));
    EXPECT_TRUE(rec.info->identity.startsWith("SMADAQ fake-1"));
    EXPECT_NEAR(rec.info->hardMaxOutputFraction, 512.0 / 1023.0, 1e-12);
    EXPECT_EQ(board.count(proto::cmd::Hello), 1);
    EXPECT_TRUE(rec.faults.empty());
}

// A board that ran its standalone program (PROTOCOL.md) says so with M frames: the driver hands them
// on as notices (the rig's log and the recording's events), not as faults or malformed frames.
TEST(SerialDaq, SurfacesTheBoardsStandaloneProgramAsNotices) {
    FakeDaqBoard board;
    SerialDaq daq(configFor(board));
    Recorder rec(&daq);
    std::vector<QString> notices;
    QObject::connect(&daq, &DaqDevice::notice, [&](const QString& t) { notices.push_back(t); });
    daq.open();
    ASSERT_TRUE(waitUntil([&] { return rec.info.has_value(); }, 3000));
    board.sendRaw(proto::encodeDeviceMessage(5, proto::StandaloneMsg{false, "thesis-full", 30000}) +
                  proto::encodeDeviceMessage(6, proto::StandaloneMsg{true, "HOST", 1500}));
    ASSERT_TRUE(waitUntil([&] { return notices.size() >= 2; }, 2000));
    EXPECT_TRUE(notices[0].contains("standalone program thesis-full running")) << notices[0].toStdString();
    EXPECT_TRUE(notices[0].contains("30 s")) << notices[0].toStdString();
    EXPECT_TRUE(notices[1].contains("ended after 1.5 s")) << notices[1].toStdString();
    EXPECT_TRUE(notices[1].contains("HOST: a host frame arrived")) << notices[1].toStdString();
    EXPECT_TRUE(rec.faults.empty());
    EXPECT_EQ(daq.linkStats().malformed, 0u);
}

TEST(SerialDaq, DiscardsStaleInputThatArrivedBeforeTheBanner) {
    FakeDaqBoard::Behaviour b;
    b.bannerDelay_ms = 300;
    FakeDaqBoard board(b);
    // Left over from before the reset: junk and a sample frame that must not count.
    board.sendRaw("stale junk\n" + proto::encodeDeviceMessage(77, proto::SampleMsg{1, {1, 2, 3}, 4}));
    SerialDaq daq(configFor(board));
    Recorder rec(&daq);
    daq.open();
    spin(100);
    EXPECT_EQ(board.count(proto::cmd::Hello), 0) << "must wait for the banner";
    ASSERT_TRUE(waitUntil([&] { return rec.info.has_value(); }, 3000));
    daq.startStreaming(100);
    ASSERT_TRUE(waitUntil([&] { return rec.samples.size() >= 3; }, 2000));
    for (const auto& s : rec.samples) EXPECT_NE(s.counts[0], 1.0);
}

TEST(SerialDaq, HandshakesAnywayWhenNoBannerComes) {
    FakeDaqBoard::Behaviour b;
    b.banner = false; // a board that does not reset on open
    FakeDaqBoard board(b);
    auto cfg = configFor(board);
    cfg.bootTimeout_ms = 200;
    SerialDaq daq(cfg);
    Recorder rec(&daq);
    daq.open();
    ASSERT_TRUE(waitUntil([&] { return rec.info.has_value(); }, 2000));
}

TEST(SerialDaq, RefusesADeviceWithTheWrongIdentity) {
    FakeDaqBoard::Behaviour b;
    b.name = "OTHER";
    FakeDaqBoard board(b);
    SerialDaq daq(configFor(board));
    Recorder rec(&daq);
    daq.open();
    ASSERT_TRUE(waitUntil([&] { return !rec.faults.empty(); }, 3000));
    EXPECT_EQ(rec.faults[0].kind, FaultKind::HandshakeFailed);
    EXPECT_TRUE(rec.faults[0].describe().contains(QString::fromStdString(board.path())));
    EXPECT_TRUE(rec.faults[0].message.contains("OTHER"));
    EXPECT_EQ(daq.state(), SerialDaq::State::Closed);
}

TEST(SerialDaq, GivesUpWhenTheHandshakeIsNeverAnswered) {
    FakeDaqBoard::Behaviour b;
    b.answerHello = false;
    FakeDaqBoard board(b);
    auto cfg = configFor(board);
    cfg.handshakeTimeout_ms = 100;
    SerialDaq daq(cfg);
    Recorder rec(&daq);
    daq.open();
    ASSERT_TRUE(waitUntil([&] { return !rec.faults.empty(); }, 3000));
    EXPECT_EQ(rec.faults[0].kind, FaultKind::HandshakeFailed);
    EXPECT_EQ(board.count(proto::cmd::Hello), 3);
}

TEST(SerialDaq, OpenErrorsNameThePort) {
    SerialDaqConfig cfg;
    cfg.port = "/dev/does-not-exist-sma";
    SerialDaq daq(cfg);
    Recorder rec(&daq);
    daq.open();
    ASSERT_EQ(rec.faults.size(), 1u);
    EXPECT_EQ(rec.faults[0].kind, FaultKind::OpenFailed);
    EXPECT_TRUE(rec.faults[0].describe().contains("/dev/does-not-exist-sma"));
}

TEST(SerialDaq, AnImpossibleBaudRateIsAnErrorNotASubstitute) {
    FakeDaqBoard board;
    auto cfg = configFor(board);
    cfg.baud = -250000;
    SerialDaq daq(cfg);
    Recorder rec(&daq);
    daq.open();
    ASSERT_EQ(rec.faults.size(), 1u);
    EXPECT_EQ(rec.faults[0].kind, FaultKind::OpenFailed);
    EXPECT_TRUE(rec.faults[0].message.contains("baud"));
    EXPECT_EQ(daq.state(), SerialDaq::State::Closed);
}

TEST(SerialDaq, StreamsNumberedSamplesWithDeviceTimestamps) {
    FakeDaqBoard board;
    board.setAdc(600, 500, 300);
    SerialDaq daq(configFor(board));
    Recorder rec(&daq);
    ASSERT_TRUE(openAndStream(daq, rec, 100));
    EXPECT_EQ(rec.rate, 100);
    ASSERT_TRUE(waitUntil([&] { return rec.samples.size() >= 30; }, 2000));
    for (std::size_t i = 1; i < rec.samples.size(); ++i) {
        EXPECT_GT(rec.samples[i].seq, rec.samples[i - 1].seq);
        EXPECT_NEAR(rec.samples[i].t_s - rec.samples[i - 1].t_s, 0.010, 1e-9);
    }
    EXPECT_EQ(rec.samples.back().counts[0], 600);
    EXPECT_EQ(rec.samples.back().counts[2], 300);
    EXPECT_EQ(rec.link.framesMissed, 0u);
    EXPECT_EQ(rec.link.rejected(), 0u);
}

TEST(SerialDaq, AsksForAveragedSamplesAndTakesSingleConversionsFromFirmware10) {
    // The fake board is firmware 1.0: it ignores the request in the hello, streams S frames.
    FakeDaqBoard board;
    board.setAdc(600, 500, 300);
    SerialDaq daq(configFor(board));
    Recorder rec(&daq);
    ASSERT_TRUE(openAndStream(daq, rec, 100));
    ASSERT_TRUE(waitUntil([&] { return rec.samples.size() >= 10; }, 2000));
    const auto cmds = board.commands();
    ASSERT_FALSE(cmds.empty());
    EXPECT_EQ(cmds.front().cmd, proto::cmd::Hello);
    EXPECT_EQ(cmds.front().arg, std::optional<std::uint32_t>(proto::kFeatureAveraged));
    EXPECT_EQ(rec.info->identity.contains(QStringLiteral("averaged")), false);
    EXPECT_EQ(rec.samples.back().counts[0], 600);
    EXPECT_EQ(rec.samples.back().adcAverages, 1);
}

TEST(SerialDaq, TakesAveragedSamplesInTenthsOfACountFromFirmware11) {
    FakeDaqBoard::Behaviour b;
    b.averaging = true; // grants the feature, streams P frames: each count + 0.5, n = 16
    FakeDaqBoard board(b);
    board.setAdc(600, 500, 300);
    SerialDaq daq(configFor(board));
    Recorder rec(&daq);
    ASSERT_TRUE(openAndStream(daq, rec, 100));
    ASSERT_TRUE(waitUntil([&] { return rec.samples.size() >= 10; }, 2000));
    EXPECT_TRUE(rec.info->identity.contains(QStringLiteral("averaged ADC"))) << rec.info->identity.toStdString();
    EXPECT_DOUBLE_EQ(rec.samples.back().counts[0], 600.5);
    EXPECT_DOUBLE_EQ(rec.samples.back().counts[1], 500.5);
    EXPECT_DOUBLE_EQ(rec.samples.back().counts[2], 300.5);
    EXPECT_EQ(rec.samples.back().adcAverages, 16);
    for (std::size_t i = 1; i < rec.samples.size(); ++i)
        EXPECT_NEAR(rec.samples[i].t_s - rec.samples[i - 1].t_s, 0.010, 1e-9);
    EXPECT_EQ(rec.link.rejected(), 0u);
}

TEST(SerialDaq, ABareHelloWhenAveragingIsNotWantedGetsSingleConversions) {
    FakeDaqBoard::Behaviour b;
    b.averaging = true;
    FakeDaqBoard board(b);
    board.setAdc(600, 500, 300);
    SerialDaqConfig cfg = configFor(board);
    cfg.averagedSamples = false;
    SerialDaq daq(cfg);
    Recorder rec(&daq);
    ASSERT_TRUE(openAndStream(daq, rec, 100));
    ASSERT_TRUE(waitUntil([&] { return rec.samples.size() >= 5; }, 2000));
    EXPECT_FALSE(board.commands().front().arg);
    EXPECT_EQ(rec.samples.back().counts[0], 600);
    EXPECT_EQ(rec.samples.back().adcAverages, 1);
}

TEST(SerialDaq, RejectsARateTheFirmwareCannotPace) {
    FakeDaqBoard board;
    SerialDaq daq(configFor(board));
    Recorder rec(&daq);
    daq.open();
    ASSERT_TRUE(waitUntil([&] { return rec.info.has_value(); }, 3000));
    daq.startStreaming(300); // 1000/300 ms is not a whole tick
    ASSERT_EQ(rec.faults.size(), 1u);
    EXPECT_EQ(rec.faults[0].kind, FaultKind::CommandRejected);
    EXPECT_FALSE(rec.faults[0].fatal);
    EXPECT_EQ(daq.state(), SerialDaq::State::Ready);
}

TEST(SerialDaq, CountsGarbageCorruptionAndLossAndKeepsStreaming) {
    FakeDaqBoard::Behaviour b;
    b.garbageEvery = 5;
    b.corruptEvery = 7;
    b.dropEvery = 11;
    FakeDaqBoard board(b);
    SerialDaq daq(configFor(board));
    Recorder rec(&daq);
    ASSERT_TRUE(openAndStream(daq, rec, 200));
    ASSERT_TRUE(waitUntil([&] { return rec.samples.size() >= 150; }, 3000));
    EXPECT_GT(rec.link.garbageBytes, 0u);
    EXPECT_GT(rec.link.crcErrors, 0u);
    EXPECT_GT(rec.link.seqGaps, 0u);
    // Corrupted and dropped samples are both proven lost by the numbering.
    EXPECT_GE(rec.link.framesMissed, rec.link.crcErrors);
    EXPECT_EQ(daq.state(), SerialDaq::State::Streaming);
    EXPECT_TRUE(rec.faults.empty());
}

TEST(SerialDaq, SurvivesAGarbageFloodWithoutBlocking) {
    // 2 kB of junk before every sample at 200 Hz: 16 times what 250000 baud can carry.
    FakeDaqBoard::Behaviour b;
    b.floodBytesPerSample = 2000;
    FakeDaqBoard board(b);
    SerialDaq daq(configFor(board));
    Recorder rec(&daq);
    ASSERT_TRUE(openAndStream(daq, rec, 200));
    const std::size_t before = rec.samples.size();
    ASSERT_TRUE(waitUntil([&] { return rec.samples.size() >= before + 100; }, 5000))
        << (rec.faults.empty() ? std::string("no fault") : rec.faults[0].describe().toStdString());
    EXPECT_GT(rec.link.rejected(), 3000u); // every stray $ starts a frame the next one truncates
    EXPECT_EQ(daq.state(), SerialDaq::State::Streaming);
    EXPECT_TRUE(rec.faults.empty());
}

TEST(SerialDaq, NothingButGarbageIsALostLinkAndSaysSo) {
    FakeDaqBoard board;
    SerialDaq daq(configFor(board));
    Recorder rec(&daq);
    ASSERT_TRUE(openAndStream(daq, rec, 100));
    board.setSilent(true);
    std::string junk(200000, 'x');
    board.sendRaw(junk); // sendRaw bypasses silence: a board at the wrong baud rate
    spin(1);
    ASSERT_TRUE(waitUntil([&] { return rec.hasFault(FaultKind::Lost); }, 1000));
    EXPECT_TRUE(rec.faults.back().message.contains("garbage")) << rec.faults.back().message.toStdString();
}

TEST(SerialDaq, FeedsTheFirmwareWatchdogWhileStreamingAndWhenIdle) {
    FakeDaqBoard board;
    SerialDaq daq(configFor(board));
    Recorder rec(&daq);
    daq.open();
    ASSERT_TRUE(waitUntil([&] { return rec.info.has_value(); }, 3000));
    spin(450);
    EXPECT_GE(board.count(proto::cmd::Query), 3) << "idle: Q every 100 ms";
    daq.startStreaming(100);
    spin(450);
    EXPECT_GE(board.count(proto::cmd::Heartbeat), 3) << "streaming: K every 100 ms";
    EXPECT_TRUE(rec.faults.empty());
}

TEST(SerialDaq, OutputIsAckedWithTheValueTheDeviceApplied) {
    FakeDaqBoard board; // hard max 512/1023
    SerialDaq daq(configFor(board));
    Recorder rec(&daq);
    ASSERT_TRUE(openAndStream(daq, rec));
    daq.setOutput(0.25);
    daq.setOutput(0.9);
    ASSERT_TRUE(waitUntil([&] { return rec.outputs.size() >= 2; }, 1000));
    EXPECT_NEAR(rec.outputs[0].first, std::lround(0.25 * 1023) / 1023.0, 1e-12);
    EXPECT_FALSE(rec.outputs[0].second);
    EXPECT_NEAR(rec.outputs[1].first, 512.0 / 1023.0, 1e-12);
    EXPECT_TRUE(rec.outputs[1].second);
    ASSERT_TRUE(waitUntil([&] { return rec.samples.back().outputFraction > 0.4; }, 1000));
}

TEST(SerialDaq, StopSetsTheOutputToZeroBeforeStoppingTheStream) {
    FakeDaqBoard board;
    SerialDaq daq(configFor(board));
    Recorder rec(&daq);
    ASSERT_TRUE(openAndStream(daq, rec));
    daq.setOutput(0.3);
    spin(50);
    daq.stopStreaming();
    ASSERT_TRUE(waitUntil([&] { return !board.streaming(); }, 1000));
    auto cmds = board.commands();
    ASSERT_GE(cmds.size(), 2u);
    // The last output command before X is O 0.
    std::size_t x = cmds.size();
    for (std::size_t i = 0; i < cmds.size(); ++i)
        if (cmds[i].cmd == proto::cmd::Stop) x = i;
    ASSERT_LT(x, cmds.size());
    ASSERT_GE(x, 1u);
    EXPECT_EQ(cmds[x - 1].cmd, proto::cmd::Output);
    EXPECT_EQ(cmds[x - 1].arg, 0u);
    EXPECT_EQ(board.duty(), 0);
}

TEST(SerialDaq, CloseSetsTheOutputToZero) {
    FakeDaqBoard board;
    SerialDaq daq(configFor(board));
    Recorder rec(&daq);
    ASSERT_TRUE(openAndStream(daq, rec));
    daq.setOutput(0.3);
    ASSERT_TRUE(waitUntil([&] { return board.duty() > 0; }, 1000));
    daq.close();
    ASSERT_TRUE(waitUntil([&] { return board.duty() == 0; }, 1000));
    EXPECT_EQ(rec.closed, 1);
}

TEST(SerialDaq, DetectsAPeerThatDiedWithin250msAndStaysQuietAfterwards) {
    FakeDaqBoard board;
    SerialDaq daq(configFor(board));
    Recorder rec(&daq);
    ASSERT_TRUE(openAndStream(daq, rec));
    spin(100);
    const std::size_t received = rec.samples.size();
    QElapsedTimer t;
    t.start();
    board.die();
    ASSERT_TRUE(waitUntil([&] { return rec.hasFault(FaultKind::Lost); }, 1000));
    EXPECT_LT(t.elapsed(), 250);
    EXPECT_GE(rec.samples.size(), received) << "samples already received are kept";
    EXPECT_EQ(daq.state(), SerialDaq::State::Closed);
    EXPECT_TRUE(rec.faults.back().describe().contains(QString::fromStdString(board.path())));
    // No spinning on ReadError once the port is closed.
    const double cpu0 = threadCpu_s();
    spin(300);
    EXPECT_LT(threadCpu_s() - cpu0, 0.3 * 0.15);
}

TEST(SerialDaq, DetectsASilentBoardWithin250ms) {
    FakeDaqBoard board;
    SerialDaq daq(configFor(board));
    Recorder rec(&daq);
    ASSERT_TRUE(openAndStream(daq, rec));
    QElapsedTimer t;
    t.start();
    board.setSilent(true);
    ASSERT_TRUE(waitUntil([&] { return rec.hasFault(FaultKind::Lost); }, 1000));
    EXPECT_LT(t.elapsed(), 250);
}

TEST(SerialDaq, DetectsASilentBoardWhenIdleToo) {
    FakeDaqBoard board;
    SerialDaq daq(configFor(board));
    Recorder rec(&daq);
    daq.open();
    ASSERT_TRUE(waitUntil([&] { return rec.info.has_value(); }, 3000));
    board.setSilent(true);
    QElapsedTimer t;
    t.start();
    ASSERT_TRUE(waitUntil([&] { return rec.hasFault(FaultKind::Lost); }, 1000));
    EXPECT_LT(t.elapsed(), 300);
}

TEST(SerialDaq, ReportsTheFirmwareWatchdogAndAnUnexpectedReboot) {
    FakeDaqBoard board;
    SerialDaq daq(configFor(board));
    Recorder rec(&daq);
    ASSERT_TRUE(openAndStream(daq, rec));
    board.sendRaw(proto::encodeDeviceMessage(999, proto::FaultMsg{"WDT", 0x12C}));
    ASSERT_TRUE(waitUntil([&] { return rec.hasFault(FaultKind::DeviceWatchdog); }, 1000));
    EXPECT_FALSE(rec.faults.back().fatal);
    board.reboot();
    ASSERT_TRUE(waitUntil([&] { return rec.hasFault(FaultKind::DeviceReset); }, 1000));
    EXPECT_TRUE(rec.faults.back().fatal);
    EXPECT_EQ(daq.state(), SerialDaq::State::Closed);
}

TEST(SerialDaq, ReconnectFindsTheSameBoardByUsbIdentityUnderANewPath) {
    auto first = std::make_unique<FakeDaqBoard>();
    SerialDaqConfig cfg;
    cfg.port = QString::fromStdString(first->path());
    cfg.usb = UsbIdentity{0x2341, 0x0043, "SMA123"};
    QString currentPath = cfg.port;
    SerialDaq daq(cfg);
    daq.setPortLister([&] {
        return QList<PortCandidate>{{"/dev/ttyOTHER", 0x2341, 0x0043, true, "ELSE"},
                                    {currentPath, 0x2341, 0x0043, true, "SMA123"}};
    });
    Recorder rec(&daq);
    ASSERT_TRUE(openAndStream(daq, rec));
    first->die();
    ASSERT_TRUE(waitUntil([&] { return rec.hasFault(FaultKind::Lost); }, 1000));
    first.reset();
    FakeDaqBoard second; // the board came back under another path
    currentPath = QString::fromStdString(second.path());
    rec.info.reset();
    daq.open();
    ASSERT_TRUE(waitUntil([&] { return rec.info.has_value(); }, 3000));
    EXPECT_EQ(rec.info->port, currentPath);
}

TEST(SerialDaq, RunsOnItsOwnThread) {
    FakeDaqBoard board;
    IoThread io("daq");
    auto* daq = io.host(std::make_unique<SerialDaq>(configFor(board)));
    std::atomic<int> blocks{0};
    std::atomic<bool> opened{false};
    QThread* seenThread = nullptr;
    QObject receiver;
    QObject::connect(daq, &DaqDevice::opened, &receiver, [&] { opened = true; });
    QObject::connect(daq, &DaqDevice::samplesReady, &receiver, [&](const RawBlockPtr&) {
        seenThread = QThread::currentThread();
        ++blocks;
    });
    post(daq, [daq] { daq->open(); });
    ASSERT_TRUE(waitUntil([&] { return opened.load(); }, 3000));
    post(daq, [daq] { daq->startStreaming(100); });
    ASSERT_TRUE(waitUntil([&] { return blocks >= 3; }, 2000));
    EXPECT_EQ(seenThread, QThread::currentThread()) << "blocks arrive queued in the receiver's thread";
    EXPECT_EQ(daq->thread(), io.thread());
}
