#pragma once
// SimbodyStandardPlant: the standard RTHS model in Simbody (the shaking
// table's transfer function is 1). No table: the sprung masses of the
// vehicle chain on Sliders (as in SimbodyPlant), the wheel set following the
// track exactly, and the bridge's modal coordinates owned by the
// BridgeCoupling force element (forces/BridgeCoupling.h), which also
// applies the primary suspension force. One continuous system.

#include <Simbody.h>

#include "bridge/ModalBridge.h"
#include "bridge/TrackIrregularity.h"
#include "bridge/VbiParams.h"
#include "controllers/loop/SampledLoop.h"
#include "forces/BridgeCoupling.h"
#include "models/Parameters.h"

namespace vrths {

class SimbodyStandardPlant {
public:
    SimbodyStandardPlant(const PlantParams& plant, const ModalBridge& bridge, const VbiParams& vbi,
                         const TrackIrregularity& irregularity);
    SimbodyStandardPlant(const SimbodyStandardPlant&) = delete;
    SimbodyStandardPlant& operator=(const SimbodyStandardPlant&) = delete;

    const SimTK::MultibodySystem& getSystem() const { return m_system; }
    SimTK::MultibodySystem& updSystem() { return m_system; }
    const BridgeCoupling& getCoupling() const { return *m_coupling; }

    /// Default state: vehicle in static equilibrium, bridge at rest.
    SimTK::State makeInitialState();
    /// The sample of the wheel set (as the "table"), masses, and extras
    /// x_vehicle, F_I, y_ref, irregularity, midspan_1..K; state realized
    /// through Acceleration.
    PlantSample sample(const SimTK::State& state) const;

private:
    SimTK::MultibodySystem m_system;
    SimTK::SimbodyMatterSubsystem m_matter;
    SimTK::GeneralForceSubsystem m_forces;
    std::vector<SimTK::MobilizedBody::Slider> m_masses;
    const BridgeCoupling* m_coupling = nullptr;
    VbiParams m_vbi;
    int m_spans;
};

}  // namespace vrths
