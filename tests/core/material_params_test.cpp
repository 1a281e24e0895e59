#include <gtest/gtest.h>

#include <algorithm>

#include "model/material_params.h"

using namespace sma;

namespace {
bool anyContains(const std::vector<std::string>& v, const std::string& s) {
    for (const auto& x : v)
        if (x.find(s) != std::string::npos) return true;
    return false;
}
} // namespace

TEST(MaterialParams, BuiltinSetsLoadAndValidate) {
    for (const char* name : {"thesis-table-3.1", "thesis-table-6.1"}) {
        MaterialParams p = loadParams(name);
        EXPECT_EQ(p.name, name);
        EXPECT_TRUE(p.validate().empty()) << name;
        EXPECT_DOUBLE_EQ(p.d_mm, 0.125);
        EXPECT_DOUBLE_EQ(p.spring.L0_mm, 250.0);
        EXPECT_DOUBLE_EQ(p.spring.Ks_N_per_mm, 0.24);
    }
    auto names = builtinParamNames();
    EXPECT_NE(std::find(names.begin(), names.end(), "thesis-table-3.1"), names.end());
}

TEST(MaterialParams, BuiltinTemperaturesAreTheThesisTables) {
    MaterialParams a = loadParams("thesis-table-3.1");
    EXPECT_DOUBLE_EQ(a.material.As, 60);
    EXPECT_DOUBLE_EQ(a.material.Af, 75);
    EXPECT_DOUBLE_EQ(a.material.Ms, 58);
    EXPECT_DOUBLE_EQ(a.material.Mf, 45);
    MaterialParams b = loadParams("thesis-table-6.1");
    EXPECT_DOUBLE_EQ(b.material.As, 46.75);
    EXPECT_DOUBLE_EQ(b.material.Af, 61.75);
    EXPECT_DOUBLE_EQ(b.material.Ms, 57.58);
    EXPECT_DOUBLE_EQ(b.material.Mf, 47.24);
    EXPECT_DOUBLE_EQ(b.beam.geometry.EI_Nmm2, 2764.58);
    ASSERT_TRUE(b.beam.convection.has_value());
    EXPECT_EQ(b.beam.convection->model, ConvectionModel::HeatingCooling);
}

TEST(MaterialParams, JsonRoundTripIsExact) {
    MaterialParams p = loadParams("thesis-table-3.1");
    p.resistivity = ResistivityModel::Modified;
    p.R_series_ohm = 0.2;
    p.convection.scale = 0.9;
    json::Value j = p.toJson();
    MaterialParams q = MaterialParams::fromJson(json::parse(json::dump(j)));
    EXPECT_EQ(json::dump(q.toJson()), json::dump(j));
    EXPECT_EQ(q.resistivity, ResistivityModel::Modified);
    EXPECT_DOUBLE_EQ(q.R_series_ohm, 0.2);
    EXPECT_DOUBLE_EQ(q.convection.scale, 0.9);
    ASSERT_TRUE(q.extra.find("sources"));
}

TEST(MaterialParams, ValidationNamesEveryBadField) {
    MaterialParams p = loadParams("thesis-table-3.1");
    p.material.Mf = 60;      // >= Ms
    p.material.As = 80;      // >= Af
    p.material.sigma_s = 120; // >= sigma_f
    p.material.Da = -1;
    p.d_mm = 0;
    p.spring.L0_mm = 0;
    p.initial.xiS0 = 1.2;
    auto e = p.validate();
    EXPECT_TRUE(anyContains(e, "material.Mf_C")) << e.size();
    EXPECT_TRUE(anyContains(e, "material.As_C"));
    EXPECT_TRUE(anyContains(e, "material.sigma_s_MPa"));
    EXPECT_TRUE(anyContains(e, "material.Da_MPa"));
    EXPECT_TRUE(anyContains(e, "wire.d_mm"));
    EXPECT_TRUE(anyContains(e, "spring.L0_mm"));
    EXPECT_TRUE(anyContains(e, "initial_state.xiS0"));
    EXPECT_THROW(p.validateOrThrow(), std::invalid_argument);
}

TEST(MaterialParams, NegativeConvectionIsRejected) {
    MaterialParams p = loadParams("thesis-table-3.1");
    p.convection.model = ConvectionModel::LinearAlpha;
    p.convection.h0 = 2e-4;
    p.convection.alpha1 = -0.01; // h < 0 above 126 °C
    EXPECT_TRUE(anyContains(p.validate(), "thermal.convection"));
}

TEST(MaterialParams, JsonErrorsNameMissingUnknownAndMistypedFields) {
    json::Value j = loadParams("thesis-table-3.1").toJson();
    j["material"].asObject().erase(j["material"].asObject().begin()); // drop Cva
    j["material"].set("Ms", 58.0);                                    // typo key
    j["spring"].set("Ks_N_per_mm", "stiff");                          // wrong type
    try {
        MaterialParams::fromJson(j);
        FAIL() << "expected an error";
    } catch (const std::invalid_argument& e) {
        std::string m = e.what();
        EXPECT_NE(m.find("material.Cva_J_per_K_mm3: missing"), std::string::npos) << m;
        EXPECT_NE(m.find("material.Ms: unknown key"), std::string::npos) << m;
        EXPECT_NE(m.find("spring.Ks_N_per_mm: must be a number"), std::string::npos) << m;
    }
}

TEST(MaterialParams, UnknownSpecNamesTheBuiltins) {
    try {
        loadParams("/nonexistent/params.json");
        FAIL();
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("thesis-table-3.1"), std::string::npos);
    }
}

TEST(MaterialParams, ConsistentInitialStateHasZeroInvariant) {
    // eps_l of the builtins is chosen so the initial state lies on the constitutive manifold.
    MaterialParams p = loadParams("thesis-table-3.1");
    const double A = 3.14159265358979 * p.d_mm * p.d_mm / 4;
    const double eps = p.material.eps0 - p.initial.sigma0 * A / (p.spring.Ks_N_per_mm * p.spring.L0_mm);
    const double C = p.initial.sigma0 - p.material.Dm * (eps - p.material.eps_l * p.initial.xiS0);
    EXPECT_NEAR(C, 0.0, 0.01);
}

TEST(MaterialParams, UncertaintySectionRoundTripsAndDefaultsToTheDesignPriorsWhenAbsent) {
    json::Value j = loadParams("thesis-table-3.1").toJson();
    j["uncertainty"].set("transformation_T_sd_C", 1.0);
    j["uncertainty"].set("stiffness_rel_sd", 0.02);
    const MaterialParams p = MaterialParams::fromJson(j);
    EXPECT_EQ(p.uncertainty.transformation_T_sd_C, 1.0);
    EXPECT_EQ(p.uncertainty.stiffness_rel_sd, 0.02);
    EXPECT_EQ(MaterialParams::fromJson(p.toJson()).uncertainty.stiffness_rel_sd, 0.02);
    // A set written before the section existed (a recording's params_json) keeps the defaults.
    auto& top = j.asObject();
    top.erase(std::remove_if(top.begin(), top.end(), [](const auto& kv) { return kv.first == "uncertainty"; }), top.end());
    const MaterialParams old = MaterialParams::fromJson(j);
    const ParameterUncertainty def;
    EXPECT_EQ(old.uncertainty.h_rel_sd, def.h_rel_sd);
    EXPECT_EQ(old.uncertainty.transformation_T_sd_C, def.transformation_T_sd_C);
    EXPECT_EQ(old.uncertainty.stiffness_rel_sd, def.stiffness_rel_sd);
}

TEST(MaterialParams, ImpossibleUncertaintiesAreRejectedNamingTheField) {
    MaterialParams p = loadParams("thesis-table-3.1");
    p.uncertainty.h_rel_sd = 0.0;           // a zero prior would make the estimator's covariance singular
    p.uncertainty.R_series_sd_ohm = 5.0;    // beyond the estimator's +-3 ohm clamp
    const auto e = p.validate();
    EXPECT_TRUE(anyContains(e, "uncertainty.h_rel_sd (0)")) << e.size();
    EXPECT_TRUE(anyContains(e, "uncertainty.R_series_sd_ohm (5)")) << e.size();
    json::Value j = loadParams("thesis-table-3.1").toJson();
    j["uncertainty"].set("Ks_sd", 0.01);    // not a key
    try {
        MaterialParams::fromJson(j);
        FAIL() << "expected an error";
    } catch (const std::invalid_argument& x) {
        EXPECT_NE(std::string(x.what()).find("uncertainty.Ks_sd: unknown key"), std::string::npos) << x.what();
    }
}

TEST(MaterialParams, PhysicallyImpossibleValuesAreRefusedNamingFieldValueAndRange) {
    // The values issue 20 found passing `params check`, each on its own.
    struct Case {
        const char* expect;
        void (*set)(MaterialParams&);
    };
    const Case cases[] = {
        {"wire.d_mm (1e+308) must be in [0.01, 5] mm", [](MaterialParams& p) { p.d_mm = 1e308; }},
        {"wire.d_mm (0.001) must be in [0.01, 5] mm", [](MaterialParams& p) { p.d_mm = 0.001; }},
        {"thermal.convection: convection coefficient h must be in (0, 0.01]", [](MaterialParams& p) { p.convection.h0 = 1e10; }},
        {"material.Cva_J_per_K_mm3 (1e-300) must be in [0.0001, 0.1] J/(K mm^3)", [](MaterialParams& p) { p.material.Cva = 1e-300; }},
        {"initial_state.sigma0_MPa (1e+300) must be in [0, 2000] MPa", [](MaterialParams& p) { p.initial.sigma0 = 1e300; }},
        {"spring.Ks_N_per_mm (1e+300) must be in [0.0001, 1000] N/mm", [](MaterialParams& p) { p.spring.Ks_N_per_mm = 1e300; }},
        {"spring.L0_mm (1e+308) must be in [1, 10000] mm", [](MaterialParams& p) { p.spring.L0_mm = 1e308; }},
        {"material.As_C (-1e+308) must be in [-150, 250] °C", [](MaterialParams& p) { p.material.As = -1e308; }},
        {"material.Af_C (1e+308) must be in [-150, 250] °C", [](MaterialParams& p) { p.material.Af = 1e308; }},
        {"material.Da_MPa (1e+12) must be in [1000, 300000] MPa", [](MaterialParams& p) { p.material.Da = 1e12; }},
        {"beam.EI_Nmm2 (1e+300) must be in [0.001, 1e+09] N mm^2", [](MaterialParams& p) { p.beam.geometry.EI_Nmm2 = 1e300; }},
    };
    for (const Case& c : cases) {
        MaterialParams p = loadParams("thesis-table-3.1");
        c.set(p);
        const auto e = p.validate();
        EXPECT_TRUE(anyContains(e, c.expect)) << c.expect << "\n got: " << (e.empty() ? "(valid)" : e.front());
    }
}
