#pragma once
// SimbodyCarStandardPlant: the standard model of the car on the bridge in
// Simbody (docs/MODEL.md section 14.8): no tables, the car's bodies as in
// SimbodyCarPlant (SimbodyCar), its wheel sets following the track under
// their tables' axles exactly, and the bridge's modal coordinates owned by
// the CarBridgeCoupling force element, which also loads the bridge with
// the axles' forces. One continuous system.

#include <Simbody.h>

#include <memory>

#include "SimbodyCar.h"
#include "bridge/ModalBridge.h"
#include "bridge/TrackIrregularity.h"
#include "bridge/VbiParams.h"
#include "controllers/loop/SampledLoop.h"
#include "forces/CarBridgeCoupling.h"
#include "models/Parameters.h"

namespace vrths {

class SimbodyCarStandardPlant {
public:
    SimbodyCarStandardPlant(const PlantParams& plant, const ModalBridge& bridge, const VbiParams& vbi,
                            const TrackIrregularity& irregularity);
    SimbodyCarStandardPlant(const SimbodyCarStandardPlant&) = delete;
    SimbodyCarStandardPlant& operator=(const SimbodyCarStandardPlant&) = delete;

    SimTK::MultibodySystem& updSystem() { return m_system; }
    /// The car at rest in static equilibrium, the bridge at rest.
    SimTK::State makeInitialState();
    /// Every platen's motion as its table's (x, v, a; F_actuator 0: no
    /// table), the car's q and q'', and the extras of carStandardExtras();
    /// state realized through Acceleration.
    PlantSample sample(const SimTK::State& state) const;

private:
    SimTK::MultibodySystem m_system;
    SimTK::SimbodyMatterSubsystem m_matter;
    SimTK::GeneralForceSubsystem m_forces;
    std::unique_ptr<SimbodyCar> m_car;
    CarBridgeCoupling* m_coupling = nullptr;  // owned by its Force::Custom
    VbiParams m_vbi;
    int m_spans;
};

/// The extras of the car's standard models, in order: x_vehicle (the front
/// axle), F_I_1..4, y_axle_1..4, irregularity_1..4, midspan_1..K.
std::vector<std::pair<std::string, double>> carStandardExtras(double xFront, const std::vector<double>& load,
                                                              const std::vector<double>& track,
                                                              const std::vector<double>& irregularity,
                                                              const std::vector<double>& midspans);

}  // namespace vrths
