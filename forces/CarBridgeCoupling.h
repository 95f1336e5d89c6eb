#pragma once
// CarBridgeCoupling: the standard model's coupling of the modal bridge to
// the Simbody car (docs/MODEL.md section 14.8): the car's tables are ideal
// (transfer function 1), so each wheel set follows the mean track under its
// table's axles exactly. A Simbody custom force element that owns the
// bridge's modal coordinates as Z variables (one continuous system, exact
// rigid contact), moves the wheel sets for the car's CarSuspension
// (WheelsetMotion) and loads the bridge with the axles' forces. The same
// equations as bridge/CarStandardModel.h, written independently:
//   axle i at x_i = x_front(t) - d_i: y_i = -phi_i^T q + z(x_i), y_i', b_i, z_i''
//   the wheel sets z_w = G y, z_w' = G y' (G averages over a table's axles)
//   R = W + G (F1 + m_w z_w''), F1 the primary forces (CarSuspension::primaryForces)
//   (M + U U^T) q'' = -C q' - K q + Phi (W + G F1 + m_w G (v^2 z'' - b)),  U = m_w^1/2 Phi G
// solved by the Woodbury identity with the 4x4 capacitance I + U^T M^-1 U
// (M diagonal), where the Eigen model factors the whole modal mass matrix.
//
// Each axle's span is a discrete variable, changed only by the
// SupportPassageHandler at the instants an axle is over a support
// (bridge/CarSubstructure.h supportPassageTimes): the track's slope kinks
// there, and an integrator step must end at the kink with the old span's
// mode shapes and start after it with the new one's, or it is first order.
//
// Z layout: z[0..n) = q_j [m], z[n..2n) = q_j' [m/s], j = span*N + n - 1.
// Error weights: 1/(1 mm) on q, 1/(1 cm/s) on q' (setErrorWeights).

#include <Simbody.h>

#include <Eigen/Dense>
#include <vector>

#include "CarSuspension.h"
#include "bridge/ModalBridge.h"
#include "bridge/TrackIrregularity.h"
#include "bridge/VbiParams.h"

namespace vrths {

class CarBridgeCoupling : public SimTK::Force::Custom::Implementation, public WheelsetMotion {
public:
    CarBridgeCoupling(const SimTK::GeneralForceSubsystem& forces, const ModalBridge& bridge,
                      const VbiParams& vbi, const TrackIrregularity& irregularity, const PlantParams& plant);

    /// The car's suspension whose primary forces load the bridge (set once,
    /// before the system is realized; it outlives nothing it is given).
    void setSuspension(const CarSuspension& suspension) { m_suspension = &suspension; }

    void calcForce(const SimTK::State&, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<SimTK::Vec3>&,
                   SimTK::Vector&) const override {}
    SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }
    bool dependsOnlyOnPositions() const override { return false; }
    void realizeTopology(SimTK::State& state) const override;
    void realizeAcceleration(const SimTK::State& state) const override;
    void setErrorWeights(SimTK::State& state) const;

    void wheelsets(const SimTK::State& state, double* x, double* v) const override;

    /// Sets each axle's span (-1: off the bridge) to the one it is on just
    /// after the state's time (at the start, and at each support passage).
    void updateSpans(SimTK::State& state) const;

    struct Axles {
        std::vector<double> tableX, tableV, tableA;     ///< each platen [m, m/s, m/s^2]
        std::vector<double> load, track, irregularity;  ///< R_i [N], y_i, z(x_i) [m]
    };
    /// The platens' motion and the axles' loads; state realized through Velocity.
    Axles axles(const SimTK::State& state) const;
    double midspanDeflection(const SimTK::State& state, int span) const;
    int numModes() const { return m_n; }

private:
    struct Track {
        Eigen::MatrixXd Phi;               // n x 4
        Eigen::Vector4d y, yd, b, ddz, z;  // per axle
        bool onBridge = false;
    };
    Track track(const SimTK::State& state) const;
    SimTK::Vec4 spansAt(double t) const;
    /// q'' and the axles' loads.
    void solve(const SimTK::State& state, const Track& tr, Eigen::VectorXd& qdd, Eigen::Vector4d& R) const;

    const SimTK::GeneralForceSubsystem& m_forces;
    ModalBridge m_bridge;  // geometry, frequencies, modal masses (its state is unused)
    VbiParams m_vbi;
    TrackIrregularity m_irregularity;
    PlantParams m_plant;
    int m_n, m_tables;
    Eigen::Matrix4d m_G;
    const CarSuspension* m_suspension = nullptr;
    mutable SimTK::ZIndex m_z0;
    mutable SimTK::DiscreteVariableIndex m_spans;  // Vec4: each axle's span, -1 off the bridge
};

/// Stops the integrator at every support passage of an axle and moves the
/// axle to its new span there (CarBridgeCoupling::updateSpans).
class SupportPassageHandler : public SimTK::ScheduledEventHandler {
public:
    SupportPassageHandler(const CarBridgeCoupling& coupling, std::vector<double> times)
        : m_coupling(coupling), m_times(std::move(times)) {}
    SimTK::Real getNextEventTime(const SimTK::State& state, bool includeCurrentTime) const override;
    void handleEvent(SimTK::State& state, SimTK::Real accuracy, bool& shouldTerminate) const override;

private:
    const CarBridgeCoupling& m_coupling;
    std::vector<double> m_times;  // ascending [s]
};

}  // namespace vrths
