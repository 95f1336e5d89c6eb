#pragma once
// BridgeCoupling: the standard RTHS model's coupling of the modal bridge to
// any specimen's wheel sets in Simbody ("1 as the transfer function of the
// shaking tables": each wheel set follows the track under its table's
// axles exactly; docs/MODEL.md sections 7 and 14.8). A Simbody custom force
// element that owns the bridge's modal coordinates as Z variables, so that
// specimen and bridge are integrated as one continuous system (exact rigid
// contact), moves the specimen's wheel sets for its suspension
// (WheelsetMotion) and loads the bridge with the axles' forces.
//
// Coordinates: specimen upward positive; bridge q and deflection downward
// positive (ModalBridge.h). The specimen's wheel sets k = 0..K-1 (its
// SpecimenDescription) stand under the consist's axles p + k
// (VbiParams physicalAxle .. + physicalAxles); each table's wheel sets move
// with the mean track of its axles, z_w = G y, and the suspension's
// wheel-set forces F (SpecimenSuspension::wheelsetForces at z_w, z_w') and
// the wheel sets' inertia load the bridge, R = W + G (F + m_w z_w'') (W_k =
// weight_k g; load = moving-force: load.force on each axle). The train's
// other axles: constant loads, or numerical quarter vehicles
// (bridge/QuarterVehicleChain.h) whose chains are Z states here. The
// bridge's q'' with the massive wheels: (M + U U^T) q'' = -C q' - K q +
// sum_i phi_i S_i, U = [Phi G m_w^1/2, phi_j m_wj^1/2 ...], by the Woodbury
// identity (M diagonal; the capacitance I + U^T M^-1 U by LDL^T, one column
// per massive wheel set on the bridge). docs/MODEL.md sections 7 and 14.8.
//
// Each axle's span is a discrete variable, changed only by the
// SupportPassageHandler at the instants an axle is over a support
// (bridge/SupportPassage.h): the track's slope kinks there, and an
// integrator step must end at the kink with the old span's mode shapes and
// start after it with the new one's, or it is first order there. The
// momentum m_w (velocity jump) of that instant is not modelled (a
// documented idealization).
//
// Z layout: z[0..n) = q_j [m], z[n..2n) = q_j' [m/s], j = span*N + n - 1;
// then the numerical vehicles' chains, vehicle-major, [x_0, x_0', x_1, ...]
// each (upward from static equilibrium [m, m/s]).
// Error weights: 1/(1 mm) on q and the chains' x, 1/(1 cm/s) on the
// velocities (setErrorWeights).

#include <Simbody.h>

#include <Eigen/Dense>
#include <functional>
#include <vector>

#include "SpecimenSuspension.h"
#include "bridge/ModalBridge.h"
#include "bridge/TrackIrregularity.h"
#include "bridge/VbiParams.h"
#include "models/Specimen.h"

namespace vrths {

class BridgeCoupling : public SimTK::Force::Custom::Implementation, public WheelsetMotion {
public:
    /// The specimen's wheel sets are vbi's physical axles (the same number).
    BridgeCoupling(const SimTK::GeneralForceSubsystem& forces, const SpecimenDescription& specimen,
                   const ModalBridge& bridge, const VbiParams& vbi, const TrackIrregularity& irregularity);

    /// F (upward on the bodies above, per wheel set [N]) with the wheel sets
    /// at x, v [m, m/s]; the state realized through Velocity.
    using WheelsetForces =
        std::function<void(const SimTK::State& state, const double* x, const double* v, double* F)>;
    /// The specimen suspension's wheel-set forces (SpecimenSuspension::
    /// wheelsetForces), set once before the system is realized; without
    /// them (a specimen without bodies) F = 0.
    void setWheelsetForces(WheelsetForces forces) { m_wheelsetForces = std::move(forces); }

    void calcForce(const SimTK::State&, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<SimTK::Vec3>&,
                   SimTK::Vector&) const override {}
    SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }
    bool dependsOnlyOnPositions() const override { return false; }
    void realizeTopology(SimTK::State& state) const override;
    void realizeAcceleration(const SimTK::State& state) const override;
    void setErrorWeights(SimTK::State& state) const;

    /// WheelsetMotion: z_w, z_w' of each wheel set [m, m/s].
    void wheelsets(const SimTK::State& state, double* x, double* v) const override;

    /// Sets each axle's span (-1: off the bridge) to the one it is on just
    /// after the state's time (at the start, and at each support passage).
    void updateSpans(SimTK::State& state) const;

    struct Axles {
        std::vector<double> tableX, tableV, tableA;     ///< each table's wheel sets [m, m/s, m/s^2]
        std::vector<double> load, track, irregularity;  ///< per wheel set's axle: R [N], y, z(x) [m]
        double trainCarbodyAccMax = 0;  ///< max_j |a| of the numerical vehicles' top masses [m/s^2]
    };
    /// The tables' motion and the axles' loads; state realized through Velocity.
    Axles axles(const SimTK::State& state) const;
    /// Midspan deflection of span k (downward) [m].
    double midspanDeflection(const SimTK::State& state, int span) const;

private:
    /// One axle on the track: its kinematics from the modes of its span.
    struct Contact {
        int span = -1;               // -1: off the bridge
        double x = 0, v = 0, b = 0;  // y, y', b
        double z = 0, ddz = 0;       // z(x), z''(x)
    };
    Contact onTrack(const SimTK::Vector& z, int span, double x, double z0, double dz, double ddz,
                    Eigen::Ref<Eigen::VectorXd> phi) const;
    /// The physical axles' contacts and their shapes (columns of phi, N each).
    void physicalTrack(const SimTK::State& state, std::vector<Contact>& c, Eigen::MatrixXd& phi) const;
    /// q'' (with zdot, every Z derivative) and the axles' outputs.
    Axles solve(const SimTK::State& state, SimTK::Vector* zdot) const;
    int numTrainChainStates() const;
    std::vector<double> spansAt(double t) const;

    const SimTK::GeneralForceSubsystem& m_forces;
    ModalBridge m_bridge;  // geometry, frequencies, modal masses (its state is unused)
    VbiParams m_vbi;
    TrackIrregularity m_irregularity;
    int m_n, m_wheelsets, m_tables;
    Eigen::MatrixXd m_G;                   // K x K table means
    Eigen::VectorXd m_wheelMass, m_W;      // m_w [kg], W = weight g [N] per wheel set
    std::vector<int> m_tableFirst;         // the first wheel set of each table
    double m_trainWeight;                  // W_j of a numerical vehicle [N]
    AxleIrregularity m_trainIrregularity;  // z, z', z'' under the numerical wheels
    WheelsetForces m_wheelsetForces;
    mutable SimTK::ZIndex m_z0;
    mutable SimTK::DiscreteVariableIndex m_spans;  // Vector: each axle's span, -1 off the bridge
};

/// Stops the integrator at every support passage of an axle and moves the
/// axle to its new span there (BridgeCoupling::updateSpans).
class SupportPassageHandler : public SimTK::ScheduledEventHandler {
public:
    SupportPassageHandler(const BridgeCoupling& coupling, std::vector<double> times)
        : m_coupling(coupling), m_times(std::move(times)) {}
    SimTK::Real getNextEventTime(const SimTK::State& state, bool includeCurrentTime) const override;
    void handleEvent(SimTK::State& state, SimTK::Real accuracy, bool& shouldTerminate) const override;

private:
    const BridgeCoupling& m_coupling;
    std::vector<double> m_times;  // ascending [s]
};

}  // namespace vrths
