#include "calibration/transformation_temperatures.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "calibration/calibration_record.h"
#include "io/number_format.h"

namespace sma::cal {
namespace {

std::string num(double v) { return formatBrief(v); }

SmaMaterial merged(const SmaMaterial& base, const TransformationTemperatures& t) {
    auto finite = [](double v, const char* field) {
        if (!std::isfinite(v)) throw std::invalid_argument(std::string(field) + " must be a finite number");
    };
    finite(t.As_C, "As_C");
    finite(t.Af_C, "Af_C");
    finite(t.Ms_C, "Ms_C");
    finite(t.Mf_C, "Mf_C");
    SmaMaterial m = base;
    m.As = t.As_C;
    m.Af = t.Af_C;
    m.Ms = t.Ms_C;
    m.Mf = t.Mf_C;
    if (t.CA_MPa_per_C) m.CA = *t.CA_MPa_per_C;
    if (t.CM_MPa_per_C) m.CM = *t.CM_MPa_per_C;
    if (!(m.Mf < m.Ms)) throw std::invalid_argument("Mf_C (" + num(m.Mf) + ") must be below Ms_C (" + num(m.Ms) + ")");
    if (!(m.As < m.Af)) throw std::invalid_argument("As_C (" + num(m.As) + ") must be below Af_C (" + num(m.Af) + ")");
    if (!(m.CA > 0) || !std::isfinite(m.CA))
        throw std::invalid_argument("CA_MPa_per_C (" + num(m.CA) + ") must be > 0");
    if (!(m.CM > 0) || !std::isfinite(m.CM))
        throw std::invalid_argument("CM_MPa_per_C (" + num(m.CM) + ") must be > 0");
    return m;
}

} // namespace

const char* zoneAlgorithmName(ZoneAlgorithm a) { return a == ZoneAlgorithm::Overlapped ? "overlapped" : "separated"; }

TemperatureCheck checkTransformationTemperatures(const MaterialParams& base, const TransformationTemperatures& t) {
    if (t.sd_C && !(*t.sd_C > 0 && *t.sd_C <= 20.0))
        throw std::invalid_argument("sd_C (" + num(*t.sd_C) + ") must be in (0, 20] °C");
    TemperatureCheck c;
    c.material = merged(base.material, t);
    const PhaseDiagram d(c.material);
    c.overlapsAtZeroStress = d.overlapsAtZeroStress();
    c.overlapRange_MPa = d.overlapStressRange(1000.0);
    c.algorithm = d.algorithm();
    const SmaMaterial& m = c.material;
    if (c.overlapsAtZeroStress)
        c.notes.push_back("Ms (" + num(m.Ms) + " C) is above As (" + num(m.As) +
                          " C): the forward and reverse zones overlap at zero stress (the DSC case of 6.2); a point in "
                          "the common area is reverse while heating and forward while cooling (6.2.1)");
    else if (c.overlapRange_MPa)
        c.notes.push_back("the zones are separate at zero stress but overlap from " + num(c.overlapRange_MPa->first) +
                          " MPa up (CA " + num(m.CA) + " and CM " + num(m.CM) +
                          " MPa/C make the transformation lines cross); the direction-aware algorithm of 6.2.1 is "
                          "used, which also handles the separated part");
    else
        c.notes.push_back("the zones do not overlap up to 1000 MPa: the position of the point picks the zone "
                          "(2.7.1-2.7.2)");
    if (m.Af < m.Ms)
        c.notes.push_back("Af (" + num(m.Af) + " C) is below Ms (" + num(m.Ms) +
                          " C): unusual for NiTi; check the DSC peaks were read in the right order");
    return c;
}

json::Value toJson(const TemperatureCheck& c) {
    json::Value j;
    j.set("overlaps_at_zero_stress", c.overlapsAtZeroStress);
    if (c.overlapRange_MPa)
        j.set("overlap_stress_range_MPa",
              json::Array{json::Value(c.overlapRange_MPa->first), json::Value(c.overlapRange_MPa->second)});
    else
        j.set("overlap_stress_range_MPa", nullptr);
    j.set("zone_algorithm", zoneAlgorithmName(c.algorithm));
    j.set("As_C", c.material.As);
    j.set("Af_C", c.material.Af);
    j.set("Ms_C", c.material.Ms);
    j.set("Mf_C", c.material.Mf);
    j.set("CA_MPa_per_C", c.material.CA);
    j.set("CM_MPa_per_C", c.material.CM);
    json::Array notes;
    for (const auto& n : c.notes) notes.emplace_back(n);
    j.set("notes", notes);
    return j;
}

MaterialParams applyTransformationTemperatures(const MaterialParams& base, const TransformationTemperatures& t,
                                               const std::string& from) {
    const TemperatureCheck c = checkTransformationTemperatures(base, t);
    MaterialParams out = base;
    out.material = c.material;
    json::Value r = toJson(c);
    json::Value prev;
    prev.set("As_C", base.material.As);
    prev.set("Af_C", base.material.Af);
    prev.set("Ms_C", base.material.Ms);
    prev.set("Mf_C", base.material.Mf);
    prev.set("CA_MPa_per_C", base.material.CA);
    prev.set("CM_MPa_per_C", base.material.CM);
    if (t.sd_C) {
        prev.set("transformation_T_sd_C", base.uncertainty.transformation_T_sd_C);
        out.uncertainty.transformation_T_sd_C = *t.sd_C;
        r.set("sd_C", *t.sd_C);
    }
    r.set("previous", prev);
    appendCalibrationRecord(out, "transformation-temperatures", from, r);
    out.validateOrThrow();
    return out;
}

} // namespace sma::cal
