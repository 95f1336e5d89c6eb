#pragma once
// SimbodyStandardPlant: the standard RTHS model in Simbody (the shaking
// tables' transfer function is 1) for any specimen: no tables, the
// specimen's bodies, its suspension with the wheel sets moved by the track,
// and the bridge's modal coordinates owned by the BridgeCoupling force
// element (forces/BridgeCoupling.h), which moves each table's wheel sets
// with the mean track under its axles and loads the bridge with the axles'
// forces. One continuous system; the integrator stops at every support
// passage of an axle (SupportPassageHandler).

#include <Simbody.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "SimbodySpecimen.h"
#include "bridge/ModalBridge.h"
#include "bridge/TrackIrregularity.h"
#include "bridge/VbiParams.h"
#include "controllers/loop/SampledLoop.h"
#include "forces/BridgeCoupling.h"
#include "models/Parameters.h"
#include "models/Specimen.h"

namespace vrths {

class SimbodyStandardPlant {
public:
    SimbodyStandardPlant(const PlantParams& plant, const ModalBridge& bridge, const VbiParams& vbi,
                         const TrackIrregularity& irregularity);
    SimbodyStandardPlant(const SimbodyStandardPlant&) = delete;
    SimbodyStandardPlant& operator=(const SimbodyStandardPlant&) = delete;

    SimTK::MultibodySystem& updSystem() { return m_system; }
    /// The specimen at rest in static equilibrium, the bridge at rest.
    SimTK::State makeInitialState();
    /// Each table's wheel sets' motion as its table's (x, v, a; F_actuator
    /// 0: no table), the specimen's q and q'', and the extras of
    /// standardExtras(); state realized through Acceleration.
    PlantSample sample(const SimTK::State& state) const;

private:
    SimTK::MultibodySystem m_system;
    SimTK::SimbodyMatterSubsystem m_matter;
    SimTK::GeneralForceSubsystem m_forces;
    std::unique_ptr<SimbodySpecimen> m_specimen;
    BridgeCoupling* m_coupling = nullptr;  // owned by its Force::Custom
    VbiParams m_vbi;
    int m_spans;
};

/// The extras of the standard models at t [s], the columns vbiColumns names
/// (bridge/VbiSubstructure.h): x_vehicle (the first wheel set's axle), each
/// wheel set's axle load R [N], track y [m] and irregularity z [m], the
/// midspans [m] and, with train = vehicles, a_train_carbody_max [m/s^2].
std::vector<std::pair<std::string, double>> standardExtras(
    const VbiParams& vbi, double t, const std::vector<double>& load, const std::vector<double>& track,
    const std::vector<double>& irregularity, const std::vector<double>& midspans, double trainCarbodyAccMax);

}  // namespace vrths
