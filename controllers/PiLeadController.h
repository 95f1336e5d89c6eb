#pragma once
// `pi-lead`: the RTHS benchmark's sample controller ("PI-P", Silva et al.
// 2020; docs/MODEL.md section 18), a phase lead on the target and a PI on
// the tracking error,
//
//   u = G_C (G_T x_r - x_m),   G_C(s) = k_p + k_i / s,   G_T(s) = (b1 s + b0) / (s + a0),
//
// both continuous designs mapped by Tustin at the sample rate
// (DiscreteFilter.h, s = (2/T_s)(1 - z^-1)/(1 + z^-1)). x_r: the target [m];
// x_m: the measured displacement (Measurement::x_table) [m]; u [m].
// Defaults the benchmark's: k_p = 2, k_i = 95 1/s, b1 = 50.83163360273612,
// b0 = a0 = 8570.397339444286 1/s (unit static gain, ~5.8 ms of lead).
//
// Keys: pi_lead.kp, pi_lead.ki, pi_lead.lead_b1, pi_lead.lead_b0, pi_lead.lead_a0.

#include "Controller.h"
#include "DiscreteFilter.h"
#include "Tunable.h"
#include "models/ParamList.h"

namespace vrths {

struct PiLeadSettings {
    double kp = 2.0;                    // proportional gain [-]
    double ki = 95.0;                   // integral gain [1/s]
    double leadB1 = 50.83163360273612;  // lead numerator's s coefficient [-]
    double leadB0 = 8570.397339444286;  // lead numerator's constant [1/s]
    double leadA0 = 8570.397339444286;  // lead denominator's constant [1/s]
    static const ParamList<PiLeadSettings>& params();
};

class PiLeadController : public Controller {
public:
    PiLeadController(const PiLeadSettings& s, double Ts);
    explicit PiLeadController(const ControllerContext& ctx);
    double update(double x_ref, const Measurement& y) override;
    std::vector<std::pair<std::string, double>> signals() const override;
    void signalValues(double* out, size_t n) const override;

    const DiscreteTransferFunction& pi() const { return m_pi; }
    const DiscreteTransferFunction& lead() const { return m_lead; }

private:
    DiscreteTransferFunction m_pi, m_lead;
    double m_target = 0;  // G_T x_r of the last update [m]
};

std::vector<ParamSpec> piLeadParameterSpecs();
std::vector<TunableParam> piLeadTunables();

}  // namespace vrths
