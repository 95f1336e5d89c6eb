#pragma once
// VbiSubstructure: the bridge as the numerical substructure of the RTHS loop
// (the paper's section 3), a ReferenceSource of the sampled loop.
//
// At sample k (t_k = k T_s), from the measured accelerations y[k]:
//   F_I[k] = (m_c + m_b + m_w) g + m_c a_c + m_b a_b + m_w a_t     (Eq. 12)
//            (load = moving-force: F_I = load.force)
//   the modal bridge advances over [t_k, t_k+1) with F_I[k] held, applied at
//   the wheel's mid-sample position x_v(t_k + T_s/2) (centres the hold, see
//   ModalBridge.h; chen-ricles takes x_v(t_k), its native timing);
//   the reference sent to the table controller is the track under the wheel
//   at the end of that sample, the target for t_k+1:
//   x_r[k] = y(t_k+1) = -w(x_v(t_k+1)) + z(x_v(t_k+1))   (upward positive)
// Recorded signals of row k: x_vehicle = x_v(t_k), y_ref = x_r[k], F_I[k],
// irregularity z(x_v(t_k+1)) and midspan_1..K, the midspan deflections
// (downward positive) at t_k, before the step.
// With the full train (train = constant, VbiParams.h) the other axles' loads
// at their own mid-sample positions x_front - d_i are summed with F_I into
// the generalized forces of the step (ModalBridge::stepWithModalLoad).

#include "BridgeParams.h"
#include "ModalBridge.h"
#include "TrackIrregularity.h"
#include "VbiParams.h"
#include "controllers/SampledLoop.h"

namespace vrths {

class VbiSubstructure : public ReferenceSource {
public:
    VbiSubstructure(const BridgeParams& bridge, const VbiParams& vbi, const PlantParams& plant,
                    const TrackIrregularityParams& irregularity, double Ts);

    double reference(long k, double t, const Measurement& y) override;
    std::vector<std::pair<std::string, double>> signals() const override;
    std::vector<std::string> signalNames() const override { return m_signalNames; }
    void signalValues(double* out, size_t n) const override;

    const ModalBridge& bridge() const { return m_bridge; }

private:
    ModalBridge m_bridge;
    VbiParams m_vbi;
    TrackIrregularity m_irregularity;
    double m_Ts;
    double m_weight;                   // (m_w + sum m_i) g [N]
    double m_wheelMass;                // m_w [kg]
    std::vector<double> m_masses;      // sprung masses [kg]
    Eigen::VectorXd m_load;            // generalized forces of the train's step [N]
    std::vector<std::string> m_signalNames;  // x_vehicle, F_I, y_ref, irregularity, midspan_1..K
    std::vector<double> m_signals;           // their values at the last sample
};

/// Names midspan_1..midspan_K of the recorded midspan deflections.
std::vector<std::string> midspanColumns(int spans);

}  // namespace vrths
