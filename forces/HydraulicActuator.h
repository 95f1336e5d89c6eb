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
// The command and Simbody's cache (CommandInvalidation). By default the
// command's discrete variable invalidates Stage::Dynamics: any force may read
// u (through command()), and after setCommand Simbody itself recomputes the
// forces and accelerations before the integrator's next step; an event
// handler's change of u lowers the state's stage, so the TimeStepper restarts
// the integrator at the sample (a new continuous interval). That costs one
// realization of Dynamics and Acceleration per sample (with the table's
// plant, 4 -> 5 realizations per sample, ~7 % of the Simbody engine's
// instructions; docs/PERFORMANCE.md).
// The fast path, CommandInvalidation::PressureRateOnly, is right only while u
// enters p_L' alone (no force, no other derivative depends on it), as in the
// table's plant (platen, suspensions and this actuator): the variable
// invalidates only Stage::Report and setCommand re-evaluates p_L' in the
// realized state, so the integrator's next step starts from the handler's
// realization (no new continuous interval: CPodes keeps its multistep
// history across the sample, where the default re-initializes it). Its first
// setCommand checks the claim on that state: it realizes copies with the
// command moved by +-1 mm and throws std::logic_error when any other
// derivative (q', u', another z') or any body or mobility force changes. The
// check sees a dependence on u at that state only; a force that reads u
// cannot use the fast path.
// The platen's q/u and the state indices are looked up in realizeModel, so an
// evaluation reads the state vectors directly.

#include <Simbody.h>

#include "models/Parameters.h"

namespace vrths {

/// What a change of the held command invalidates (see the header comment).
enum class CommandInvalidation {
    Dynamics,          ///< Simbody recomputes forces and accelerations (any force may read u)
    PressureRateOnly,  ///< fast path: setCommand re-evaluates p_L' only; checked, refused if u enters more
};

class HydraulicActuator : public SimTK::Force::Custom::Implementation {
public:
    /// platen: the body the piston pushes, on a Slider along Ground's X; its
    /// q and u are x1 and x2 (x1 = 0 at rest).
    HydraulicActuator(const SimTK::GeneralForceSubsystem& forces, const SimTK::MobilizedBody::Slider& platen,
                      const TableParams& params,
                      CommandInvalidation invalidation = CommandInvalidation::Dynamics);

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
    /// p_L' [Pa/s] as the state holds it (realized through Acceleration).
    double loadPressureRate(const SimTK::State& state) const;
    double actuatorForce(const SimTK::State& state) const;  // A_p*p_L [N]
    double command(const SimTK::State& state) const;        // held u [m]
    /// Sets the held command. With CommandInvalidation::Dynamics the state's
    /// stage drops below Dynamics (Simbody re-realizes it); with the fast
    /// path a state realized through Acceleration stays realized (p_L' is
    /// re-evaluated), and the first call checks that u enters p_L' alone.
    void setCommand(SimTK::State& state, double u) const;
    /// True when the valve's square-root argument is <= 0 in this state.
    bool valveSaturated(const SimTK::State& state) const;
    /// Number of realizeAcceleration evaluations with a clamped argument
    /// (a diagnostic; counts trial evaluations of the integrator too).
    long clampedEvaluations() const { return m_clamped; }

private:
    /// p_L' and whether the square-root argument was clamped.
    double pressureRate(const SimTK::State& state, bool& clamped) const;
    /// Writes p_L' into the state's z-derivative (counting a clamp).
    void writePressureRate(const SimTK::State& state) const;
    /// The fast path's check: throws std::logic_error when a derivative other
    /// than p_L', or a force, changes with the command at this state.
    void checkCommandEntersPressureRateOnly(const SimTK::State& state) const;

    const SimTK::GeneralForceSubsystem& m_forces;
    SimTK::MobilizedBody::Slider m_platen;
    TableParams m_p;  // Tab. 2 (units in models/Parameters.h)
    CommandInvalidation m_invalidation;
    mutable SimTK::ZIndex m_pressureIndex;                // in the force subsystem's z
    mutable SimTK::DiscreteVariableIndex m_commandIndex;  // the force subsystem's
    mutable SimTK::SubsystemIndex m_forcesIndex, m_matterIndex;
    mutable int m_platenQ = -1, m_platenU = -1;  // the platen's q and u in the matter subsystem
    mutable long m_clamped = 0;
    mutable bool m_fastPathChecked = false;
};

}  // namespace vrths
