#pragma once
// BenchmarkActuator: a Simbody custom force element implementing the RTHS
// benchmark's servo valve and actuator (Silva et al. 2020; docs/MODEL.md
// section 17), a linear model identified for the benchmark's servo-hydraulic
// actuator, on the rod (the platen's Slider along Ground's X).
//
// It owns its continuous states as three Simbody Z variables, allocated in
// realizeTopology: the servo valve's output y [N/s], its rate y' [N/s^2] and
// the actuator's force f [N]; and the held command u [m] as a discrete
// variable (zero-order hold, written by the sampled loop at each sample):
//   y'' = a1beta0 (gain u - x) - beta1 y' - beta2 y    (G_s in its own loop)
//   f'  = y - a2 x' - a3 f                             (G_a, the velocity feedback a2)
//   force on the rod along X: sat(f), sat = clipping at +-benchmark.force_limit
//   (none at 0), applied as the slider's mobility force
// x, x': the slider's q and u. The z-derivatives are written on every
// realizeAcceleration. The command invalidates Stage::Dynamics (Simbody's
// own rule: any force may read u; the integrator restarts at a sample).
// Error weights (setErrorWeights): 1/F for f, 1/(F sqrt(beta2)) for y and
// 1/(F beta2) for y', F the force limit or, without one, 8900 N (the
// actuator's capacity in a copy of the benchmark's code): the valve's
// states in the force's units at the valve's natural frequency.

#include <Simbody.h>

#include "models/Parameters.h"

namespace vrths {

class BenchmarkActuator : public SimTK::Force::Custom::Implementation {
public:
    /// rod: the body the actuator pushes, on a Slider along Ground's X (x = 0 at rest).
    BenchmarkActuator(const SimTK::GeneralForceSubsystem& forces, const SimTK::MobilizedBody::Slider& rod,
                      const BenchmarkActuatorParams& params);

    // Force::Custom::Implementation
    void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                   SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
    SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }
    bool dependsOnlyOnPositions() const override { return false; }
    void realizeTopology(SimTK::State& state) const override;
    void realizeModel(SimTK::State& state) const override;
    void realizeAcceleration(const SimTK::State& state) const override;

    /// Sets the three states' error weights (header; call after realizeModel).
    void setErrorWeights(SimTK::State& state) const;

    /// The force on the rod, sat(f) [N].
    double actuatorForce(const SimTK::State& state) const;
    /// The actuator's force state f before the limit [N].
    double forceState(const SimTK::State& state) const;
    double command(const SimTK::State& state) const;  // held u [m]
    void setCommand(SimTK::State& state, double u) const;
    /// True when the force is at its limit in this state.
    bool forceLimited(const SimTK::State& state) const;

    const BenchmarkActuatorParams& params() const { return m_p; }

private:
    const SimTK::GeneralForceSubsystem& m_forces;
    SimTK::MobilizedBody::Slider m_rod;
    BenchmarkActuatorParams m_p;
    mutable int m_z = -1;  // y, y', f from here, in the force subsystem's z
    mutable SimTK::DiscreteVariableIndex m_commandIndex;
    mutable SimTK::SubsystemIndex m_forcesIndex, m_matterIndex;
    mutable int m_rodQ = -1, m_rodU = -1;
};

}  // namespace vrths
