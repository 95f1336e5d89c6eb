#pragma once
// HydraulicActuator: a Simbody custom force element implementing the
// servo-hydraulic actuator of Eq. 13 (Guo 2017, identified for the shaking
// table at Central South University; parameters Tab. 2).
//
// It owns its continuous state, the load pressure p_L (x3 of Eq. 13), as one
// Simbody Z variable, and the held valve command u as a discrete variable
// (written by the sampled loop at each sample: zero-order hold).
//
//   force on the platen (along the table axis X):  F = A_p * p_L
//   p_L' = -(4 beta_e / V_t)(A_p x2 + C_tl p_L)
//          + (4 beta_e C_d w k_sv k_p / (V_t sqrt(rho))) (u - x1) sqrt(p_s - sgn(u - x1) p_L)
// x1, x2: platen displacement and velocity, the q and u of the platen's
// Slider along Ground's X; the force is applied as the slider's mobility
// force (the same as a body force at the platen origin along X).
// The square-root argument is clamped at zero when |p_L| reaches p_s (valve
// saturation); every clamped evaluation is counted, a NaN is never produced.
//
// State layout: one Z (p_L [Pa]), allocated in realizeTopology; one discrete
// variable (u [m]). p_L' is written on every realizeAcceleration. Its error
// weight should be 1/p_s (see setPressureErrorWeight): the default 1 would ask
// for sub-pascal accuracy.
//
// The command and the realized state. u enters p_L' alone: no force, no
// position, velocity or other acceleration depends on it. So setCommand keeps
// a state that is realized through Acceleration realized: it writes the new
// u and re-evaluates p_L' in place, and the variable is declared to
// invalidate nothing below Stage::Report. At each sample the handler realizes
// the state (for the sampled accelerations), sets u[k], and the integrator's
// next step starts from those derivatives with p_L' for u[k], instead of
// realizing Dynamics and Acceleration a second time at the same instant.
// The platen's q/u and the state indices are looked up in realizeModel, so an
// evaluation reads the state vectors directly.

#include <Simbody.h>

#include "models/Parameters.h"

namespace vrths {

class HydraulicActuator : public SimTK::Force::Custom::Implementation {
public:
    /// platen: the body the piston pushes, on a Slider along Ground's X; its
    /// q and u are x1 and x2 (x1 = 0 at rest).
    HydraulicActuator(const SimTK::GeneralForceSubsystem& forces, const SimTK::MobilizedBody::Slider& platen,
                      const TableParams& params);

    // Force::Custom::Implementation
    void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                   SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
    SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }
    bool dependsOnlyOnPositions() const override { return false; }
    void realizeTopology(SimTK::State& state) const override;
    void realizeModel(SimTK::State& state) const override;
    void realizeAcceleration(const SimTK::State& state) const override;

    /// Sets p_L's integrator error weight to 1/p_s (call after realizeModel).
    void setPressureErrorWeight(SimTK::State& state) const;

    double loadPressure(const SimTK::State& state) const;  // p_L [Pa]
    void setLoadPressure(SimTK::State& state, double pL) const;
    double actuatorForce(const SimTK::State& state) const;  // A_p*p_L [N]
    double command(const SimTK::State& state) const;        // held u [m]
    /// Sets the held command; in a state realized through Acceleration also
    /// p_L' (the one derivative that depends on u), so it stays realized.
    void setCommand(SimTK::State& state, double u) const;
    /// True when the valve's square-root argument is <= 0 in this state.
    bool valveSaturated(const SimTK::State& state) const;
    /// Number of realizeAcceleration evaluations with a clamped argument
    /// (a diagnostic; counts trial evaluations of the integrator too).
    long clampedEvaluations() const { return m_clamped; }

    const TableParams& params() const { return m_p; }

private:
    /// p_L' and whether the square-root argument was clamped.
    double pressureRate(const SimTK::State& state, bool& clamped) const;
    /// Writes p_L' into the state's z-derivative (counting a clamp).
    void writePressureRate(const SimTK::State& state) const;

    const SimTK::GeneralForceSubsystem& m_forces;
    SimTK::MobilizedBody::Slider m_platen;
    TableParams m_p;                                      // Tab. 2 (units in models/Parameters.h)
    mutable SimTK::ZIndex m_pressureIndex;                // in the force subsystem's z
    mutable SimTK::DiscreteVariableIndex m_commandIndex;  // the force subsystem's
    mutable SimTK::SubsystemIndex m_forcesIndex, m_matterIndex;
    mutable int m_platenQ = -1, m_platenU = -1;  // the platen's q and u in the matter subsystem
    mutable long m_clamped = 0;
};

}  // namespace vrths
