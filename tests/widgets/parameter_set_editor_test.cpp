#include <gtest/gtest.h>

#include <QTemporaryDir>

#include <algorithm>

#include <QLabel>

#include "widgets/editors/parameter_labels.h"
#include "widgets/editors/parameter_set_editor.h"

using sma::ui::ParameterSetEditor;

TEST(ParameterSetEditor, ABuiltinSetIsValidAndComesBackUnchanged) {
    ParameterSetEditor e;
    ASSERT_TRUE(e.loadBuiltin("thesis-table-6.1"));
    EXPECT_TRUE(e.isValid()) << e.errors().join("\n").toStdString();
    const auto p = e.params();
    ASSERT_TRUE(p);
    EXPECT_EQ(sma::json::dump(p->toJson()), sma::json::dump(sma::loadParams("thesis-table-6.1").toJson()));
}

TEST(ParameterSetEditor, RejectsAnInvalidSetAndShowsTheMessageNextToTheNamedField) {
    ParameterSetEditor e;
    ASSERT_TRUE(e.loadBuiltin("thesis-table-3.1"));
    ASSERT_TRUE(e.setFieldText("material.Mf_C", "70")); // above Ms = 58
    EXPECT_FALSE(e.isValid());
    EXPECT_FALSE(e.params());
    EXPECT_NE(e.fieldError("material.Mf_C").indexOf("material.Mf_C"), -1) << e.fieldError("material.Mf_C").toStdString();
    EXPECT_NE(e.fieldError("material.Ms_C").indexOf("must be below"), -1); // the other field it names
    EXPECT_TRUE(e.fieldError("material.As_C").isEmpty());
    ASSERT_TRUE(e.setFieldText("material.Mf_C", "45"));
    EXPECT_TRUE(e.isValid());
    EXPECT_TRUE(e.fieldError("material.Mf_C").isEmpty());
}

TEST(ParameterSetEditor, TextThatIsNotANumberIsNamedByField) {
    ParameterSetEditor e;
    ASSERT_TRUE(e.setFieldText("spring.Ks_N_per_mm", "stiff"));
    EXPECT_FALSE(e.isValid());
    EXPECT_NE(e.fieldError("spring.Ks_N_per_mm").indexOf("must be a number"), -1)
        << e.errors().join("\n").toStdString();
}

TEST(ParameterSetEditor, SwitchingTheConvectionModelOffersThatModelsFields) {
    ParameterSetEditor e;
    ASSERT_TRUE(e.setFieldText("thermal.convection.model", "linear-alpha"));
    EXPECT_TRUE(e.fieldPaths().contains("thermal.convection.alpha1_per_C"));
    EXPECT_FALSE(e.fieldPaths().contains("thermal.convection.h1_W_per_mm2K_per_C2"));
    EXPECT_FALSE(e.isValid()); // h0 = 0 from the template
    EXPECT_FALSE(e.fieldError("thermal.convection.alpha1_per_C").isEmpty() &&
                 e.fieldError("thermal.convection.h0_W_per_mm2K").isEmpty() &&
                 e.fieldError("thermal.convection.model").isEmpty());
    ASSERT_TRUE(e.setFieldText("thermal.convection.h0_W_per_mm2K", "2.35e-4"));
    EXPECT_TRUE(e.isValid()) << e.errors().join("\n").toStdString();
}

TEST(ParameterSetEditor, SavesOnlyAValidSet) {
    QTemporaryDir dir;
    ParameterSetEditor e;
    QString err;
    EXPECT_TRUE(e.saveFile(dir.filePath("ok.json"), &err)) << err.toStdString();
    ParameterSetEditor f;
    ASSERT_TRUE(f.loadFile(dir.filePath("ok.json"), &err));
    EXPECT_TRUE(f.isValid());
    e.setFieldText("wire.d_mm", "-1");
    EXPECT_FALSE(e.saveFile(dir.filePath("bad.json"), &err));
    EXPECT_NE(err.indexOf("d_mm"), -1) << err.toStdString();
}

TEST(ParameterSetEditor, ASetWithoutAnUncertaintySectionShowsTheDefaultsToEdit) {
    ParameterSetEditor e;
    sma::json::Value j = sma::loadParams("thesis-table-3.1").toJson();
    auto& top = j.asObject();
    top.erase(std::remove_if(top.begin(), top.end(), [](const auto& kv) { return kv.first == "uncertainty"; }), top.end());
    ASSERT_TRUE(e.setJson(j));
    EXPECT_EQ(e.fieldText("uncertainty.h_rel_sd"), QStringLiteral("0.2"));
    ASSERT_TRUE(e.setFieldText("uncertainty.stiffness_rel_sd", "0.02"));
    ASSERT_TRUE(e.params());
    EXPECT_EQ(e.params()->uncertainty.stiffness_rel_sd, 0.02);
}

TEST(ParameterSetEditor, EveryFieldOfTheBuiltinSetsAndConvectionModelsHasAReadableName) {
    // A field added to core's schema without a name here would show its raw JSON key.
    for (const auto& name : sma::builtinParamNames()) {
        ParameterSetEditor e;
        ASSERT_TRUE(e.loadBuiltin(QString::fromStdString(name)));
        for (const char* model : {"quadratic-T", "heating-cooling", "linear-alpha"}) {
            ASSERT_TRUE(e.setFieldText("thermal.convection.model", model));
            for (const QString& path : e.fieldPaths())
                EXPECT_TRUE(sma::ui::hasParameterLabel(path)) << name << ": " << path.toStdString();
        }
    }
}

TEST(ParameterSetEditor, LabelsShowTheSymbolAndUnitAndTheTooltipTheKeyAndItsSource) {
    ParameterSetEditor e;
    ASSERT_TRUE(e.loadBuiltin("thesis-table-3.1"));
    const auto* as = e.findChild<QLabel*>("label:material.As_C");
    ASSERT_NE(as, nullptr);
    EXPECT_EQ(as->text().trimmed(), QStringLiteral("As, austenite start (°C)"));
    EXPECT_NE(as->toolTip().indexOf("material.As_C"), -1);
    EXPECT_NE(as->toolTip().indexOf("Table 3.1"), -1) << as->toolTip().toStdString();  // the section's source
    const auto* ks = e.findChild<QLabel*>("label:spring.Ks_N_per_mm");
    ASSERT_NE(ks, nullptr);
    EXPECT_NE(ks->text().indexOf("N/mm"), -1);
    EXPECT_NE(ks->toolTip().indexOf("4.3.2"), -1) << ks->toolTip().toStdString();     // the field's own
    EXPECT_EQ(sma::ui::parameterLabel("some.unknown_key"), QStringLiteral("unknown_key"));
}
