#pragma once
// VbiSubstructure: the bridge as the numerical substructure of the RTHS loop
// (the paper's section 3; docs/MODEL.md sections 6, 7 and 14.7), a
// ReferenceSource of every table of the sampled loop, for any specimen
// (models/Specimen.h: its wheel sets, the table each stands on and their
// offsets along the train).
//
// The specimen's n axles are the consist's axles p .. p + n - 1
// (VbiParams::physicalAxle, physicalAxles; the bare table is one axle
// without weight): axle i at x_i(t) = x_front(t) - d_i. Table j carries the
// axles S_j, n_j of them. At sample k (t_k = k T_s), from each table's own
// readings y_j[k]:
//   F_L,j[k] = F_s,j - m_t,j a_j          table j's interface force (docs/MODEL.md section 6)
//   R_i[k]   = W_i + F_L,j[k] / n_j       each axle of table j, downward (W_i the wheel
//                                         set's weight x g; load = moving-force: load.force)
//   the modal bridge advances over [t_k, t_k+1) with every R_i held at
//   x_i(t_k + T_s/2) (centres the hold, ModalBridge.h; chen-ricles takes
//   x_i(t_k), its native timing);
//   y_i[k]   = -w(x_i(t_k+1)) + z(x_i(t_k+1))   each axle's target, upward
//   x_r,j[k] = the mean of y_i[k] over S_j       table j's reference, the target for t_k+1
// For the quarter vehicle R equals Eq. 12's in exact arithmetic (Newton on
// the platen and the chain); a shared platen's force is split equally over
// its axles, exact for the symmetric car.
//
// Recorded signals of row k (vbiColumns): x_vehicle = x_p(t_k); each axle's
// R (F_I), target y_i[k] (y_ref: x_r[k] for one axle) and z(x_i(t_k+1));
// midspan_1..K the midspan deflections (downward positive) at t_k, before
// the step; a_train_carbody_max (train = vehicles) max_j |a| of the
// numerical vehicles' top masses at t_k [m/s^2].
//
// The train (VbiParams.h): train = constant, the other axles' loads at their
// mid-sample positions are summed with the R_i into the step's generalized
// forces (ModalBridge::stepWithModalLoad). train = vehicles, a staggered
// coupling: vehicle j's wheel on the track of the current bridge state,
// y_j[k] = -w_k(x_j(t_k)) + z(x_j(t_k)), its chain state s_j[k]
// (QuarterVehicleChain.h), R_j = W_j + F_0j + m_wj a_j (Eq. 12) evaluated
// for the bridge step's load instant t_k + theta T (theta = 1/2 for zoh and
// newmark, 0 for chen-ricles) from the wheel's sampled track:
//   v_j[k] = (3 y_j[k] - 4 y_j[k-1] + y_j[k-2]) / 2T   (second-order backward)
//   F_0j at t_k from s_j[k], y_j[k], v_j[k], extrapolated linearly from F_0j[k-1]
//   a_j = D_k + (1 + theta) (D_k - D_k-1), D_k = (y_j[k] - 2 y_j[k-1] + y_j[k-2]) / T^2
// (lower-order forms for the first samples); then every chain advances over
// [t_k, t_k+1] by one RK4 step with its wheel moving linearly to
// y_j[k+1] = -w_k+1(x_j(t_k+1)) + z(x_j(t_k+1)). Why these forms: against
// the exactly coupled standard model (load = moving-force, controller none,
// default train and bridge, 350 km/h) the midspans are within 7e-6 of their
// peak at 1 kHz (the plain first-order backward forms gave 9e-5: the
// damper's and the wheel mass's T/2 and 3T/2 lags). The wheel-velocity kink
// at a support is seen one or two samples late (a short spike of R_j where
// phi is ~0). The chains start at rest in static equilibrium.
//
// Timing: references() is called once per sample, in sample order; it
// allocates nothing.

#include <Eigen/Core>
#include <vector>

#include "BridgeParams.h"
#include "ModalBridge.h"
#include "TrackIrregularity.h"
#include "VbiParams.h"
#include "models/Signals.h"

namespace vrths {

class VbiSubstructure : public ReferenceSource {
public:
    /// The specimen is describeSpecimen(plant) on plant.numTables() tables;
    /// each table's m_t is plant.tableParams(j).platenMass. Throws
    /// std::invalid_argument when vbi's physical axles are not the
    /// specimen's wheel sets.
    VbiSubstructure(const BridgeParams& bridge, const VbiParams& vbi, const PlantParams& plant,
                    const TrackIrregularityParams& irregularity, double Ts);

    /// T, the plant's tables.
    size_t channels() const override { return size_t(m_tables); }
    /// The one table's reference (throws std::logic_error with several
    /// tables: the loop calls references()).
    double reference(long k, double t, const Measurement& y) override;
    /// y[j] table j's readings, xr[j] its reference (header comment).
    void references(long k, double t, const Measurement* y, double* xr) override;
    std::vector<std::pair<std::string, double>> signals() const override;
    std::vector<std::string> signalNames() const override { return m_signalNames; }
    void signalValues(double* out, size_t n) const override;
    /// Table j's known part of its reference at each target's instant: the
    /// mean irregularity under its axles, out[m] = mean_i z(x_i(t + (m + 1) T_s)),
    /// the known part of x_r,j at sample t + m T_s (the bridge's part -w is
    /// not previewed: it depends on the loads). None without irregularity.
    /// Values already computed for an earlier sample are reused (the window
    /// slides by one sample per update).
    size_t previewKnownOf(size_t channel, double t, double* out, size_t n) const override;
    size_t previewKnown(double t, double* out, size_t n) const override {
        return previewKnownOf(0, t, out, n);
    }

private:
    /// The track under a wheel at x [m], upward: -w(x) + z(x).
    double trackAt(double x) const;
    /// train = vehicles: adds the numerical vehicles' forces R_j to m_load
    /// (header comment), records a_train_carbody_max.
    void addTrainVehicleLoads(double t, double tLoad);
    /// train = vehicles: every chain over [t, t + T] against the stepped bridge.
    void advanceTrainVehicles(double t);
    /// x_i(t) of the specimen's axle i [m].
    double axleAt(size_t i, double t) const { return m_vbi.frontAt(t) - m_offset[i]; }

    ModalBridge m_bridge;
    VbiParams m_vbi;
    TrackIrregularity m_irregularity;
    double m_Ts;
    int m_tables;                             // T
    std::vector<double> m_offset;             // d_i of the specimen's axles [m]
    std::vector<double> m_axleWeight;         // W_i [N]
    std::vector<std::vector<int>> m_onTable;  // S_j
    std::vector<double> m_platenMass;         // m_t,j [kg]
    std::vector<double> m_axleLoad;           // R_i of the last sample [N]
    std::vector<double> m_target;             // y_i of the last sample [m]
    Eigen::VectorXd m_load;                   // generalized forces of the step [N]
    // train = vehicles: chain states, 2 * masses per vehicle, vehicle-major,
    // and each wheel's track position at t_k-1, t_k-2 [m] (VbiParams order).
    double m_trainWeight = 0;  // W_j [N]
    long m_samples = 0;        // samples taken
    Eigen::VectorXd m_trainChains, m_trainY1, m_trainY2, m_trainYNow, m_trainYNext;
    Eigen::VectorXd m_trainF0;  // each chain's F_0 at t_k-1 [N]
    Eigen::VectorXd m_trainA;   // each wheel's second difference of the last sample [m/s^2]
    Eigen::VectorXd m_k1, m_k2, m_k3, m_k4, m_tmp, m_ds;  // one chain's scratch
    AxleIrregularity m_trainIrregularity;                 // z under the numerical wheels
    Eigen::VectorXd m_trainZ;
    std::vector<std::string> m_signalNames;  // vbiColumns
    std::vector<double> m_signals;           // their values at the last sample
    // previewKnownOf's cache per table: its known part at the targets of
    // samples m_previewStart[j], ...
    mutable std::vector<std::vector<double>> m_preview;
    mutable std::vector<long> m_previewStart;
};

/// Names midspan_1..midspan_K of the recorded midspan deflections.
std::vector<std::string> midspanColumns(int spans);
/// The vehicle-bridge columns of the substructure and of the standard
/// models, for `axles` axles of the specimen on `spans` spans: x_vehicle;
/// F_I, y_ref, irregularity (one axle) or F_I_1.., y_axle_1..,
/// irregularity_1.. (several); midspan_1..K; a_train_carbody_max with the
/// train's numerical vehicles.
std::vector<std::string> vbiColumns(int axles, int spans, bool trainVehicles);

}  // namespace vrths
