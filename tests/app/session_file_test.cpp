// The GUI state converts between QJson and the program's JSON model in memory, value by value.
#include <gtest/gtest.h>

#include <QJsonArray>

#include <cmath>
#include <limits>

#include "app/gui/session_file.h"

namespace json = sma::json;

TEST(SessionFileJson, EveryValueKindRoundTripsThroughQJson) {
    const json::Value v = json::parse(
        R"({"b": true, "n": null, "x": -2.5e-7, "i": 42, "s": "\u00e9 \"q\"", "a": [1, [false], {}], "o": {"k": []}})");
    const QJsonObject q = sma::gui::toQJson(v);
    EXPECT_EQ(q.value("x").toDouble(), -2.5e-7);
    EXPECT_EQ(q.value("s").toString(), QString::fromUtf8("\xC3\xA9 \"q\""));
    EXPECT_TRUE(q.value("n").isNull());
    EXPECT_EQ(q.value("a").toArray().size(), 3);
    EXPECT_EQ(sma::gui::fromQJson(q), v); // objects compare as key sets
}

TEST(SessionFileJson, NonFiniteNumbersBecomeNullAsInTheFiles) {
    json::Value v;
    v.set("nan", std::numeric_limits<double>::quiet_NaN());
    v.set("inf", std::numeric_limits<double>::infinity());
    const QJsonObject q = sma::gui::toQJson(v);
    EXPECT_TRUE(q.value("nan").isNull());
    EXPECT_TRUE(q.value("inf").isNull());
    EXPECT_TRUE(sma::gui::fromQJson(q).find("nan")->isNull());
}
