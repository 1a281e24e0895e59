// What a waveform's volts are across ("across": "wire" | "wire+R0"), and a waveform scaled for
// another wire.
#include <gtest/gtest.h>

#include "json/json_value.h"
#include "waveform/waveform.h"
#include "waveform/waveform_loader.h"

using namespace sma;

namespace {
Waveform parse(const std::string& text) { return Waveform::fromJson(json::parse(text)); }
}  // namespace

TEST(WaveformAcross, DefaultsToTheWireAsTheThesisAndEveryBuiltin) {
    EXPECT_EQ(parse(R"({"type":"constant","level_V":3,"duration_s":5})").across(), Waveform::Across::Wire);
    for (const char* b : {"thesis-full", "thesis-partial", "thesis-decaying", "square-10s", "sine-0.1Hz"})
        EXPECT_EQ(loadWaveform(b).across(), Waveform::Across::Wire) << b;
}

TEST(WaveformAcross, WireAndR0IsReadWrittenAndRoundTrips) {
    const Waveform w = parse(R"({"type":"constant","level_V":3,"duration_s":5,"across":"wire+R0"})");
    EXPECT_EQ(w.across(), Waveform::Across::WireR0);
    EXPECT_EQ(w.toJson().find("across")->asString(), "wire+R0");
    EXPECT_EQ(Waveform::fromJson(w.toJson()).across(), Waveform::Across::WireR0);
}

TEST(WaveformAcross, AnUnknownValueNamesTheFieldAndTheValue) {
    try {
        parse(R"({"type":"constant","level_V":3,"duration_s":5,"across":"supply"})");
        FAIL() << "accepted";
    } catch (const WaveformError& e) {
        EXPECT_NE(std::string(e.what()).find("constant.across"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("supply"), std::string::npos) << e.what();
    }
}

TEST(WaveformScaled, MultipliesEveryVoltageAndKeepsTheShapeAndTimes) {
    for (const char* b : {"thesis-full", "thesis-decaying", "square-10s"}) {
        const Waveform w = loadWaveform(b);
        const Waveform s = scaled(w, 0.36);
        EXPECT_DOUBLE_EQ(s.duration_s(), w.duration_s()) << b;
        EXPECT_EQ(s.across(), w.across());
        for (double t = 0; t < w.duration_s(); t += 0.37) EXPECT_NEAR(s.voltage(t), 0.36 * w.voltage(t), 1e-12) << b << " t " << t;
    }
    EXPECT_THROW(scaled(loadWaveform("thesis-full"), 0.0), WaveformError);
    EXPECT_THROW(scaled(loadWaveform("thesis-full"), -1.0), WaveformError);
}
