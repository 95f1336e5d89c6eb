#include "LinearModel.h"

#include <cmath>

#include "Controller.h"

namespace vrths {

namespace {

void requireNegative(const Config& cfg, const char* key, double v) {
    if (!(v < 0))
        throw ConfigError(
            key, cfg.getString(key),
            "must be < 0: a stable table model has s^3 - a33 s^2 - a32 s - a31 with positive coefficients");
}

}  // namespace

const ParamList<LinearModelParams>& LinearModelParams::params() {
    // The identified Eq. 5 model: the fields' initializers are the defaults,
    // written once. model.platen_mass's default is 0 (= table.platen_mass;
    // the field holds the resolved mass), read by fromConfig.
    using M = LinearModelParams;
    static const auto list =
        ParamList<M>()
            .real("model.a31", &M::a31, "1/s^3", "identified A(3,1) of the bare table (Eq. 5)")
            .real("model.a32", &M::a32, "1/s^2", "identified A(3,2) of the bare table (Eq. 5)")
            .real("model.a33", &M::a33, "1/s",
                  "identified A(3,3) of the bare table (Eq. 5); a0 = |a33| in the compensator")
            .real("model.b3", &M::b3, "1/s^3", "identified B(3) of the bare table (Eq. 5)",
                  ParamCheck::Positive)
            .declare(ParamSpec::real(
                "model.platen_mass", 0.0, "kg",
                "platen mass m_t of B_d = [0 0 -1/m_t] (Eq. 4) and F_L (Eq. 7); 0 = table.platen_mass",
                ParamCheck::NonNegative));
    return list;
}

std::vector<ParamSpec> linearModelParameterSpecs() { return LinearModelParams::params().specs(); }

LinearModelParams LinearModelParams::fromConfig(const Config& cfg, const TableParams& table) {
    LinearModelParams p = params().read(cfg);
    requireNegative(cfg, "model.a31", p.a31);
    requireNegative(cfg, "model.a32", p.a32);
    requireNegative(cfg, "model.a33", p.a33);
    const double m = cfg.getReal("model.platen_mass");
    p.platenMass = m > 0 ? m : table.platenMass;
    return p;
}

LinearTableModel::LinearTableModel(const LinearModelParams& p) : m_p(p) {
    m_A << 0, 1, 0,           //
        0, 0, 1,              //
        p.a31, p.a32, p.a33;  // Eq. 5
    m_B << 0, 0, p.b3;        // Eq. 5
}

std::vector<double> LinearTableModel::denominator() const { return {-m_p.a31, -m_p.a32, -m_p.a33, 1.0}; }

DiscreteModel LinearTableModel::discretizeZoh(double Ts) const {
    const auto [Phi, Gamma] = zohDiscretize(m_A, m_B, Ts);
    DiscreteModel d;
    d.Phi = Phi;
    d.Gamma = Gamma;
    d.Ts = Ts;
    return d;
}

const Config& effectiveConfig(const Config* config) {
    if (config) return *config;
    ControllerRegistry::instance();  // declares every controller's parameters first
    static const Config defaults;
    return defaults;
}

}  // namespace vrths
