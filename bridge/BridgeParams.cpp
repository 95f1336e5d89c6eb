#include "BridgeParams.h"

#include <cmath>

#include "TrackIrregularity.h"
#include "VbiParams.h"

namespace vrths {

namespace {

constexpr NamedValue<BridgeIntegrator> kIntegrators[] = {{BridgeIntegrator::Zoh, "zoh"},
                                                         {BridgeIntegrator::ChenRicles, "chen-ricles"},
                                                         {BridgeIntegrator::Newmark, "newmark"}};

}  // namespace

const ParamList<BridgeParams>& BridgeParams::params() {
    // The defaults are the fields' initializers (BridgeParams.h), written once.
    using B = BridgeParams;
    constexpr auto positive = ParamCheck::Positive;
    static const auto list =
        ParamList<B>()
            .realList(
                "bridge.spans", &B::spans, "m",
                "simply supported span lengths, comma-separated (chosen: 3 x 66 m, docs/MODEL.md section 7)",
                positive)
            .real("bridge.gap", &B::gap, "m", "gap between consecutive spans (3 x 66 + 2 x 0.1 = 198.2 m)",
                  ParamCheck::NonNegative)
            .real("bridge.EI", &B::flexuralRigidity, "N*m^2",
                  "girder flexural rigidity EI (chosen, f1 = 2.02 Hz)", positive)
            .real("bridge.mass_per_length", &B::massPerLength, "kg/m", "girder mass per unit length (chosen)",
                  positive)
            .real("bridge.damping_ratio", &B::dampingRatio, "-",
                  "modal damping ratio of every mode (0 <= zeta < 1)", ParamCheck::NonNegative,
                  {1, true, "must satisfy 0 <= zeta < 1 (underdamped modes)"})
            .integer("bridge.modes", &B::modesPerSpan, "-",
                     "modes per span (f_10 = 100 f_1 = 202 Hz for the default span)", positive,
                     {100000, false, "must be between 1 and 100000"})
            .choice(
                "bridge.integrator", &B::integrator, kIntegrators,
                "modal time integration: exact zero-order hold, Chen-Ricles, Newmark average acceleration");
    return list;
}

void declareBridgeParameters() {
    for (const auto* specs : {&BridgeParams::params().specs(), &TrackIrregularityParams::params().specs(),
                              &VbiParams::params().specs()})
        for (const ParamSpec& s : *specs) declareParameter(s);
}

const char* integratorName(BridgeIntegrator integrator) { return nameOf(kIntegrators, integrator); }

double BridgeParams::spanStart(int k) const {
    double x = 0.0;
    for (int i = 0; i < k; ++i) x += spans[size_t(i)] + gap;
    return x;
}

double BridgeParams::totalLength() const {
    return spans.empty() ? 0.0 : spanStart(numSpans() - 1) + spans.back();
}

void BridgeParams::validate() const {
    if (spans.empty()) throw ConfigError("bridge.spans", "", "the bridge needs at least one span");
    for (double L : spans)
        if (!(L > 0) || !std::isfinite(L))
            throw ConfigError("bridge.spans", formatExact(spans), "every span length must be finite and > 0");
    if (!(gap >= 0) || !std::isfinite(gap)) throw ConfigError("bridge.gap", formatExact(gap), "must be >= 0");
    if (!(flexuralRigidity > 0) || !std::isfinite(flexuralRigidity))
        throw ConfigError("bridge.EI", formatExact(flexuralRigidity), "must be > 0");
    if (!(massPerLength > 0) || !std::isfinite(massPerLength))
        throw ConfigError("bridge.mass_per_length", formatExact(massPerLength), "must be > 0");
    if (!(dampingRatio >= 0 && dampingRatio < 1))
        throw ConfigError("bridge.damping_ratio", formatExact(dampingRatio),
                          "must satisfy 0 <= zeta < 1 (underdamped modes)");
    if (modesPerSpan < 1)
        throw ConfigError("bridge.modes", std::to_string(modesPerSpan), "at least one mode per span");
}

BridgeParams BridgeParams::fromConfig(const Config& cfg) {
    const BridgeParams p = params().read(cfg);
    if (p.spans.empty())
        throw ConfigError("bridge.spans", cfg.getString("bridge.spans"),
                          "the bridge needs at least one span");
    p.validate();
    return p;
}

}  // namespace vrths
