// The JSON document model: typed access, object order, copy-on-write.
#include "json/json_value.h"

#include <gtest/gtest.h>

using namespace sma::json;

TEST(JsonValue, DefaultIsNullAndConstructorsSetTheType) {
    EXPECT_TRUE(Value().isNull());
    EXPECT_TRUE(Value(nullptr).isNull());
    EXPECT_EQ(Value(true).type(), Type::Bool);
    EXPECT_EQ(Value(2.5).asNumber(), 2.5);
    EXPECT_EQ(Value(3).asNumber(), 3.0);
    EXPECT_EQ(Value(1LL << 40).asNumber(), 1099511627776.0);
    EXPECT_EQ(Value("abc").asString(), "abc");
    EXPECT_EQ(Value(std::string_view("sv")).asString(), "sv");
    EXPECT_EQ(Value(Array{1, 2}).size(), 2u);
    EXPECT_EQ(Value(Object{{"a", 1}}).size(), 1u);
    EXPECT_EQ(Value(3.0).size(), 0u);
}

TEST(JsonValue, WrongTypeAccessThrowsTypeErrorNamingBothTypes) {
    Value v("text");
    try {
        v.asNumber();
        FAIL();
    } catch (const TypeError& e) {
        EXPECT_STREQ(e.what(), "JSON value is string, expected number");
    }
    EXPECT_THROW(v.asBool(), TypeError);
    EXPECT_THROW(v.asArray(), TypeError);
    EXPECT_THROW(v.asObject(), TypeError);
    EXPECT_THROW(Value(1).asString(), TypeError);
    EXPECT_THROW(Value(1).set("a", 1), TypeError);
    EXPECT_THROW(Value(1).push_back(1), TypeError);
}

TEST(JsonValue, SetKeepsInsertionOrderAndReplacesInPlace) {
    Value v;
    v.set("z", 1);
    v.set("a", 2);
    v.set("m", 3);
    v.set("a", 20);
    const Object& o = v.asObject();
    ASSERT_EQ(o.size(), 3u);
    EXPECT_EQ(o[0].first, "z");
    EXPECT_EQ(o[1].first, "a");
    EXPECT_EQ(o[1].second.asNumber(), 20.0);
    EXPECT_EQ(o[2].first, "m");
}

TEST(JsonValue, FindReturnsNullptrWhenAbsentOrNotAnObject) {
    Value v(Object{{"a", 1}});
    ASSERT_NE(v.find("a"), nullptr);
    EXPECT_EQ(v.find("b"), nullptr);
    EXPECT_EQ(Value(Array{}).find("a"), nullptr);
    EXPECT_TRUE(v.contains("a"));
    EXPECT_FALSE(v.contains("b"));
}

TEST(JsonValue, SubscriptInsertsNullAndTurnsNullIntoObject) {
    Value v;
    v["x"]["y"] = 5;
    EXPECT_TRUE(v.isObject());
    EXPECT_EQ(v["x"]["y"].asNumber(), 5.0);
    EXPECT_TRUE(v["new"].isNull());
    EXPECT_EQ(v.size(), 2u);
}

TEST(JsonValue, PushBackTurnsNullIntoArray) {
    Value v;
    v.push_back(1);
    v.push_back("two");
    ASSERT_TRUE(v.isArray());
    EXPECT_EQ(v.asArray()[1].asString(), "two");
}

TEST(JsonValue, CopiesAreIndependentAfterMutation) {
    Value a;
    a.set("list", Array{1, 2, 3});
    a.set("obj", Object{{"k", "v"}});
    Value b = a;
    b.set("extra", true);
    b["list"].push_back(4);
    b["obj"].set("k", "changed");
    b.asObject()[0].second.asArray()[0] = 100;

    EXPECT_FALSE(a.contains("extra"));
    EXPECT_EQ(a.find("list")->size(), 3u);
    EXPECT_EQ(a.find("list")->asArray()[0].asNumber(), 1.0);
    EXPECT_EQ(a.find("obj")->find("k")->asString(), "v");
    EXPECT_EQ(b.find("list")->size(), 4u);
    EXPECT_EQ(b.find("list")->asArray()[0].asNumber(), 100.0);
}

TEST(JsonValue, ConstAccessSharesStorageAndMutableAccessDetaches) {
    const Value a(Array{1, 2, 3});
    Value b = a;
    const Value& bc = b;
    EXPECT_EQ(&a.asArray(), &bc.asArray()); // a copy shares until mutated
    b.asArray();                            // mutable access: copy on write
    EXPECT_NE(&a.asArray(), &bc.asArray());
    EXPECT_EQ(a, b);
}

TEST(JsonValue, EqualityComparesObjectsAsKeySets) {
    Value a(Object{{"x", 1}, {"y", Array{true, nullptr}}});
    Value b(Object{{"y", Array{true, nullptr}}, {"x", 1}});
    EXPECT_EQ(a, b);
    b.set("x", 2);
    EXPECT_NE(a, b);
    EXPECT_NE(Value(1), Value("1"));
    EXPECT_NE(Value(Array{1, 2}), Value(Array{2, 1}));
    EXPECT_NE(Value(Object{{"x", 1}}), Value(Object{{"x", 1}, {"y", 1}}));
}
