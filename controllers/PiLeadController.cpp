#include "PiLeadController.h"

#include "LinearModel.h"

namespace vrths {

const ParamList<PiLeadSettings>& PiLeadSettings::params() {
    using S = PiLeadSettings;
    static const auto list =
        ParamList<S>()
            .real("pi_lead.kp", &S::kp, "-",
                  "pi-lead: proportional gain k_p of the PI on the error (benchmark: 2)",
                  ParamCheck::NonNegative)
            .real("pi_lead.ki", &S::ki, "1/s",
                  "pi-lead: integral gain k_i of the PI on the error (benchmark: 95)",
                  ParamCheck::NonNegative)
            .real("pi_lead.lead_b1", &S::leadB1, "-",
                  "pi-lead: b1 of the lead G_T = (b1 s + b0)/(s + a0) on the target (benchmark: "
                  "50.83163360273612)")
            .real("pi_lead.lead_b0", &S::leadB0, "1/s",
                  "pi-lead: b0 of the lead G_T (benchmark: 8570.397339444286)")
            .real("pi_lead.lead_a0", &S::leadA0, "1/s",
                  "pi-lead: a0 of the lead G_T, its pole at -a0 (benchmark: 8570.397339444286)",
                  ParamCheck::Positive);
    return list;
}

std::vector<ParamSpec> piLeadParameterSpecs() { return PiLeadSettings::params().specs(); }

std::vector<TunableParam> piLeadTunables() {
    return {keyTunable("pi_lead.kp", "-", "proportional gain k_p of the PI", TuneScale::Log, 0.1, 20),
            keyTunable("pi_lead.ki", "1/s", "integral gain k_i of the PI", TuneScale::Log, 1, 1000)};
}

PiLeadController::PiLeadController(const PiLeadSettings& s, double Ts)
    : m_pi(tustin({s.ki, s.kp}, {0.0, 1.0}, Ts)), m_lead(tustin({s.leadB0, s.leadB1}, {s.leadA0, 1.0}, Ts)) {}

PiLeadController::PiLeadController(const ControllerContext& ctx)
    : PiLeadController(PiLeadSettings::params().read(effectiveConfig(ctx.config)), ctx.Ts) {}

double PiLeadController::update(double x_ref, const Measurement& y) {
    m_target = m_lead.step(x_ref);
    return m_pi.step(m_target - y.x_table);
}

std::vector<std::pair<std::string, double>> PiLeadController::signals() const {
    return {{"x_lead", m_target}};
}

void PiLeadController::signalValues(double* out, size_t n) const { putSignals(out, n, {m_target}); }

}  // namespace vrths
