#include <gtest/gtest.h>

#include <QTemporaryDir>

#include "waveform/waveform_loader.h"
#include "widgets/editors/waveform_designer.h"

using sma::Waveform;
using sma::ui::WaveformDesigner;

TEST(WaveformDesigner, EveryBuiltinRoundTripsThroughTheFormAsTheSameJson) {
    WaveformDesigner d;
    for (const auto& name : sma::builtinWaveformNames()) {
        const Waveform w = sma::builtinWaveform(name);
        d.setWaveform(w);
        QString err;
        const auto back = d.waveform(&err);
        ASSERT_TRUE(back) << name << ": " << err.toStdString();
        EXPECT_EQ(sma::json::dump(back->toJson()), sma::json::dump(w.toJson())) << name;
    }
}

TEST(WaveformDesigner, SavedFileLoadsIntoAFreshDesignerUnchanged) {
    QTemporaryDir dir;
    const QString path = dir.filePath("w.json");
    WaveformDesigner a;
    const auto j = sma::json::parse(R"({"type":"decaying-sine","name":"mine","duration_s":42.5,"Vmax_V":7.25,
        "offset_V":3.1,"amplitude_V":2.9,"decay_s":17.3,"frequency_Hz":0.123456789,"phase_deg":-33.3})");
    QString err;
    ASSERT_TRUE(a.setJson(j, &err)) << err.toStdString();
    ASSERT_TRUE(a.saveFile(path, &err)) << err.toStdString();
    WaveformDesigner b;
    ASSERT_TRUE(b.loadFile(path, &err)) << err.toStdString();
    EXPECT_EQ(sma::json::dump(b.waveform()->toJson()), sma::json::dump(Waveform::fromJson(j).toJson()));
    EXPECT_EQ(b.waveform()->voltage(10.0), Waveform::fromJson(j).voltage(10.0));
}

TEST(WaveformDesigner, AnInvalidShapeIsRefusedWithTheFieldNamed) {
    WaveformDesigner d;
    QString err;
    EXPECT_FALSE(d.setJson(sma::json::parse(R"({"type":"square","duration_s":10,"high_V":5,"period_s":0})"), &err));
    EXPECT_NE(err.indexOf("period_s"), -1) << err.toStdString();
    // A pwl table whose times go backwards: the form says so and hands out nothing.
    ASSERT_TRUE(d.setJson(sma::json::parse(R"({"type":"pwl","points":[[0,0],[5,3],[10,0]]})"), &err));
    auto j = d.formJson();
    j.set("points", sma::json::parse("[[0,0],[5,3],[4,0]]"));
    ASSERT_TRUE(d.setJson(sma::json::parse(R"({"type":"pwl","points":[[0,0],[5,3],[10,0]]})")));
    EXPECT_FALSE(d.setJson(j, &err));
    EXPECT_NE(err.indexOf("points"), -1) << err.toStdString();
}

TEST(WaveformDesigner, FlagsAWaveformAboveTheRigLimit) {
    WaveformDesigner d;
    d.setWaveform(sma::builtinWaveform("thesis-full")); // 7 V peak
    d.setRigLimit(9.0);
    EXPECT_TRUE(d.warning().isEmpty()) << d.warning().toStdString();
    d.setRigLimit(6.0);
    EXPECT_NE(d.warning().indexOf("6.00"), -1) << d.warning().toStdString();
}
