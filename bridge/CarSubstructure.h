#pragma once
// CarSubstructure: the bridge as the numerical substructure of the RTHS of
// the whole car on its tables (docs/MODEL.md section 14.7), a ReferenceSource
// of every table of the sampled loop.
//
// The car's four axles, front to rear, stand at x_i(t) = x_front(t) - d_i,
// d = [0, 2 l_t, 2 l_c, 2 l_c + 2 l_t], x_front(t) = -run.approach + v t
// (VbiParams: the car's axles are its consist). Table j carries the wheel
// sets S_j (models/Specimen.h wheelsetsOnTable), n_j of them.
// At sample k (t_k = k T_s), from each table's readings y_j[k]:
//   F_L,j[k] = F_s,j - m_t a_j          table j's interface force (Eq. 7:
//                                       load cell less the platen's inertia)
//   R_i[k]   = W_i + F_L,j[k] / n_j     each axle of table j, downward
//              (W_i = (m_c/4 + m_t/2 + m_w) g; load = moving-force: R_i = W_i)
//   the modal bridge advances over [t_k, t_k+1) with every R_i held at
//   x_i(t_k + T_s/2) (chen-ricles: x_i(t_k)), as VbiSubstructure's one load;
//   y_i[k]   = -w(x_i(t_k+1)) + z(x_i(t_k+1))    each axle's target, upward
//   x_r,j[k] = mean of y_i[k] over S_j           table j's reference
// A shared platen's force is split equally over its axles; for the
// symmetric car this is exact, and it is the split whose power the platen's
// mean motion delivers (docs/MODEL.md 14.7).
// Recorded signals of row k: x_vehicle = x_front(t_k); F_I_1..4 the axle
// loads; y_axle_1..4 the axles' targets; irregularity_1..4 z under each
// axle at t_k+1; midspan_1..K (downward) at t_k, before the step.

#include <Eigen/Core>
#include <vector>

#include "BridgeParams.h"
#include "ModalBridge.h"
#include "TrackIrregularity.h"
#include "VbiParams.h"
#include "models/Signals.h"

namespace vrths {

class CarSubstructure : public ReferenceSource {
public:
    CarSubstructure(const BridgeParams& bridge, const VbiParams& vbi, const PlantParams& plant,
                    const TrackIrregularityParams& irregularity, double Ts);

    size_t channels() const override { return size_t(m_tables); }
    /// Table 1's reference; the loop calls references().
    double reference(long k, double t, const Measurement& y) override;
    void references(long k, double t, const Measurement* y, double* xr) override;
    std::vector<std::pair<std::string, double>> signals() const override;
    std::vector<std::string> signalNames() const override { return m_signalNames; }
    void signalValues(double* out, size_t n) const override;
    /// Table j's known part: the mean irregularity under its axles at each
    /// target's instant, out[m] = mean_i z(x_i(t + (m + 1) T_s)); the
    /// values of an earlier sample are reused (the window slides).
    size_t previewKnownOf(size_t channel, double t, double* out, size_t n) const override;
    size_t previewKnown(double t, double* out, size_t n) const override {
        return previewKnownOf(0, t, out, n);
    }

    const ModalBridge& bridge() const { return m_bridge; }

private:
    ModalBridge m_bridge;
    VbiParams m_vbi;
    TrackIrregularity m_irregularity;
    double m_Ts;
    int m_tables;
    std::vector<std::vector<int>> m_onTable;  // S_j
    std::vector<double> m_platenMass;         // m_t of each table [kg]
    double m_axleWeight;                      // W_i [N]
    Eigen::VectorXd m_load;                   // generalized forces of the step [N]
    std::vector<double> m_axleLoad, m_target;
    std::vector<std::string> m_signalNames;
    std::vector<double> m_signals;
    // previewKnownOf's cache per table: its known part at the targets of
    // samples m_previewStart[j], ...
    mutable std::vector<std::vector<double>> m_preview;
    mutable std::vector<long> m_previewStart;
};

}  // namespace vrths
