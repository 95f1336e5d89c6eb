#pragma once
// SuspensionChain: the vehicle's suspensions (docs/MODEL.md section 2) as one
// Simbody custom force element. The bodies of the chain each move along
// Ground's X axis on a Slider (q = displacement from the rest position,
// u = its rate), so a linear spring between neighbours with its rest length
// equal to their rest distance and a linear damper are, exactly in 1-D,
//
//   F_i = k_i (x_lo - x_i) + c_i (v_lo - v_i)   on mass i, -F_i on "lo",
//
// "lo" being mass i-1, or for i = 0 the body below the chain (the platen)
// when given. This is the same physics as a TwoPointLinearSpring plus a
// TwoPointLinearDamper per suspension, computed in one pass from the
// sliders' q and u (no station or transform look-ups) and applied as
// mobility forces along the sliders.
//
// No state of its own. The sliders' q/u indices are looked up in realizeModel
// (the first stage that knows them), so calcForce reads the state vectors
// directly.

#include <Simbody.h>

#include <optional>
#include <vector>

namespace vrths {

class SuspensionChain : public SimTK::Force::Custom::Implementation {
public:
    /// masses: the chain's bodies, each on a Slider along Ground's X, from the
    /// bottom up; lower: the Slider body below mass 0 (nullopt: suspension 0
    /// is applied by someone else, e.g. the standard model's BridgeCoupling).
    /// stiffnesses[i], dampings[i]: suspension below mass i [N/m, N*s/m].
    SuspensionChain(std::optional<SimTK::MobilizedBody> lower, std::vector<SimTK::MobilizedBody> masses,
                    std::vector<double> stiffnesses, std::vector<double> dampings);

    // Force::Custom::Implementation
    void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                   SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
    SimTK::Real calcPotentialEnergy(const SimTK::State& state) const override;
    bool dependsOnlyOnPositions() const override { return false; }
    void realizeModel(SimTK::State& state) const override;

private:
    /// Bottom body first (when given), then the masses.
    std::vector<SimTK::MobilizedBody> m_bodies;
    std::vector<double> m_k, m_c;            // per suspension i, below mass i
    int m_first;                             // index in m_bodies of mass 0 (1 with a lower body, else 0)
    mutable SimTK::SubsystemIndex m_matter;  // the bodies' matter subsystem
    mutable std::vector<int> m_q, m_u;       // its q and u index of each body
};

}  // namespace vrths
