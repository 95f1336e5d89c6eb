#pragma once
// BridgeCoupling: the standard RTHS model's coupling of the modal bridge to
// the Simbody vehicle ("1 as the transfer function of the shaking table":
// the wheel set follows the track under it exactly). A Simbody custom force
// element that owns the bridge's modal coordinates as Z variables, so the
// vehicle-bridge system is integrated as one continuous system (exact rigid
// wheel-rail contact, docs/MODEL.md section 7, first of the workable forms).
//
// Coordinates: vehicle upward positive; bridge q and deflection downward
// positive (ModalBridge.h); x_v(t) = -run.approach + v t on the track.
// Wheel set (not a Simbody body: its motion is kinematic):
//   x_w = -sum_j phi_j(x_v) q_j + z(x_v)
//   x_w' = -sum_j (phi_j q_j' + v phi_j' q_j) + v z'
//   x_w'' = -(phi^T q'' + b) + v^2 z'',  b = sum_j (2 v phi_j' q_j' + v^2 phi_j'' q_j)
// Primary suspension force on the first sprung mass (applied by this element):
//   F_1 = k_1 (x_w - x_1) + c_1 (x_w' - x_1')
// Contact force on the bridge, downward (Eq. 12 with the true accelerations):
//   R = (m_w + sum m_i) g + F_1 + m_w x_w''        (load = quarter-vehicle)
//   R = load.force                                 (load = moving-force)
// Bridge, each mode j (only the modes of the span under the wheel are loaded):
//   M_j q_j'' + 2 zeta w_j M_j q_j' + w_j^2 M_j q_j = phi_j R
// With R depending on q'' through x_w'' the loaded modes solve
//   (M + m_w phi phi^T) q'' = -C q' - K q + phi (W + F_1 + m_w (v^2 z'' - b))
// by the Sherman-Morrison formula (M is diagonal). At a support the wheel's
// velocity jumps (the deflection line has a kink there); the momentum
// m_w (jump) of that instant is not modelled (a documented idealization).
//
// The full train of numerical quarter vehicles (train = vehicles,
// VbiParams.h): each wheel follows the track under it rigidly like the
// physical one; its chain (bridge/QuarterVehicleChain.h) is Z states here, its
// force R_j = W_j + F_0j + m_wj x_wj'' loads the modes of its span. With
// several wheel masses on the bridge the loaded modes solve
//   (M + sum_w m_w phi_w phi_w^T) q'' = -C q' - K q + sum_w phi_w S_w
// by the Woodbury identity: a dense LDL^T of the capacitance matrix of the
// wheels on the bridge (at most one per axle) per evaluation.
//
// Z layout: z[0..n) = q_j [m], z[n..2n) = q_j' [m/s], j = span*N + n - 1;
// then the numerical vehicles' chains, vehicle-major, [x_0, x_0', x_1, ...]
// each (upward from static equilibrium [m, m/s]).
// Error weights: 1/(1 mm) on q and the chains' x, 1/(1 cm/s) on the
// velocities (setErrorWeights).

#include <Simbody.h>

#include <optional>

#include "bridge/ModalBridge.h"
#include "bridge/TrackIrregularity.h"
#include "bridge/VbiParams.h"

namespace vrths {

struct BridgeCouplingVehicle {
    double wheelMass = 633.5;          // m_w [kg]
    double totalMass = 5370.75;        // m_w + sum m_i [kg]
    double primaryStiffness = 886000;  // k_1 [N/m]
    double primaryDamping = 10000;     // c_1 [N*s/m]
};

class BridgeCoupling : public SimTK::Force::Custom::Implementation {
public:
    /// firstMass: the sprung mass on the primary suspension; nullopt when
    /// the wheel set carries nothing.
    BridgeCoupling(const SimTK::GeneralForceSubsystem& forces, std::optional<SimTK::MobilizedBody> firstMass,
                   const ModalBridge& bridge, const VbiParams& vbi, const TrackIrregularity& irregularity,
                   const BridgeCouplingVehicle& vehicle);

    void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                   SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
    SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }
    bool dependsOnlyOnPositions() const override { return false; }
    void realizeTopology(SimTK::State& state) const override;
    void realizeAcceleration(const SimTK::State& state) const override;

    void setErrorWeights(SimTK::State& state) const;

    struct Wheel {
        double x = 0, v = 0, a = 0;     // wheel-set displacement, velocity, acceleration (up) [m, m/s, m/s^2]
        double contactForce = 0;        // R, downward on the bridge [N]
        double irregularity = 0;        // z(x_v) [m]
        double trainCarbodyAccMax = 0;  // max_j |a| of the numerical vehicles' top masses [m/s^2]
    };
    /// The wheel and the contact force; state realized through Velocity.
    Wheel wheel(const SimTK::State& state) const;
    /// Midspan deflection of span k (downward) [m].
    double midspanDeflection(const SimTK::State& state, int span) const;
    int numModes() const { return m_n; }

private:
    /// The wheel; with zdot, all of this element's Z derivatives (q', q'',
    /// the chains'); the heart of the element.
    /// kinematicsOnly: the physical wheel's x, x' and z alone (what calcForce needs).
    Wheel solve(const SimTK::State& state, SimTK::Vector* zdot, bool kinematicsOnly = false) const;
    int numTrainChainStates() const;
    double primaryForce(const SimTK::State& state, double xw, double vw) const;

    const SimTK::GeneralForceSubsystem& m_forces;
    std::optional<SimTK::MobilizedBody> m_firstMass;
    ModalBridge m_bridge;  // geometry, frequencies, modal masses (its state is unused)
    VbiParams m_vbi;
    TrackIrregularity m_irregularity;
    BridgeCouplingVehicle m_vehicle;
    int m_n;
    double m_trainWeight;                  // W_j of a numerical vehicle [N]
    AxleIrregularity m_trainIrregularity;  // z, z', z'' under the numerical wheels
    mutable SimTK::ZIndex m_z0;
};

}  // namespace vrths
