#pragma once
// SimbodyPlant: the shaking tables with the specimen standing on them as one
// Simbody multibody system (docs/MODEL.md sections 2 and 14.5), built from
// the specimen's description (models/Specimen.h): the quarter vehicle on
// its one table, the car on its 1, 2 or 4 tables, or the bare table.
//
// What it builds (every translation along Ground's X axis, the table axis;
// no gravity: the specimen is recumbent, coordinates from static
// equilibrium):
//   - each table's platen: a body on a Slider from Ground; its mass is the
//     platen's m_t plus the wheel sets fixed on it (rigid contact: a wheel
//     set moves with its platen, so a separate welded body would only add
//     work), at the mean position of those wheel sets along the vehicle;
//   - the specimen's bodies: SimbodySpecimen (a Slider for the bounce, a Pin
//     only for a body that pitches);
//   - the suspensions: one SpecimenSuspension force element (every element
//     of the description, each wheel set carried by its table's platen);
//   - one HydraulicActuator (Eq. 13, its own p_L) per table, pushing its
//     platen, on the fast path of the held command
//     (CommandInvalidation::PressureRateOnly: no force of this plant reads
//     u; each actuator checks it at the first sample); or, with
//     actuator.model = benchmark, one BenchmarkActuator per table (its
//     valve's and force's states), the platen then the rod with
//     benchmark.rod_mass instead of m_t;
//   - the anchors (the spring specimen's k_e, c_e to the ground): Simbody's
//     own MobilityLinearSpring and MobilityLinearDamper on the platen's slider.

#include <Simbody.h>

#include <memory>
#include <vector>

#include "SimbodySpecimen.h"
#include "controllers/loop/SampledLoop.h"
#include "forces/BenchmarkActuator.h"
#include "forces/HydraulicActuator.h"
#include "models/Parameters.h"
#include "models/Specimen.h"

namespace vrths {

class SimbodyPlant {
public:
    explicit SimbodyPlant(const PlantParams& params);
    SimbodyPlant(const SimbodyPlant&) = delete;
    SimbodyPlant& operator=(const SimbodyPlant&) = delete;

    const SimTK::MultibodySystem& getSystem() const { return m_system; }
    SimTK::MultibodySystem& updSystem() { return m_system; }
    /// Table j's Eq. 13 actuator (actuator.model = eq13).
    const HydraulicActuator& getActuator(int table = 0) const { return *m_actuators[size_t(table)]; }
    /// The specimen's bodies (its coordinates in the description's order).
    const SimbodySpecimen& getSpecimen() const { return *m_specimen; }

    /// The system's default state, at rest (p_L = 0, u = 0), with the
    /// pressures' error weights set; realized through Model.
    SimTK::State makeInitialState();

    /// True plant quantities: every table's, the specimen's q and q'' as
    /// x_masses, a_masses (the description's order); the state realized
    /// through Acceleration.
    PlantSample sample(const SimTK::State& state) const;
    /// Holds each table's command u[j] [m].
    void setCommands(SimTK::State& state, const std::vector<double>& u) const;
    /// Valve-clamped derivative evaluations, all tables.
    long clampedEvaluations() const;

private:
    SimTK::MultibodySystem m_system;
    SimTK::SimbodyMatterSubsystem m_matter;
    SimTK::GeneralForceSubsystem m_forces;
    std::vector<SimTK::MobilizedBody::Slider> m_platens;
    std::unique_ptr<SimbodySpecimen> m_specimen;
    std::vector<const HydraulicActuator*> m_actuators;   // owned by their Force::Custom
    std::vector<const BenchmarkActuator*> m_benchmarks;  // likewise; one of the two is empty
    mutable std::vector<double> m_rates;                 // scratch: the coordinates' rates of a sample
};

}  // namespace vrths
