#pragma once
// SimbodyCarPlant: the whole car on its 1, 2 or 4 shaking tables as one
// Simbody multibody system (docs/MODEL.md section 14.5).
//
// What it builds (every translation along Ground's X axis, the table axis;
// no gravity: the car is recumbent, coordinates from static equilibrium):
//   - each table's platen: a body on a Slider from Ground; its mass is the
//     platen's m_t plus the wheel sets fixed on it (rigid contact: a wheel
//     set moves with its platen), at the mean position of those wheel sets
//     along the car;
//   - the car body and the two bogies: SimbodyCar (a Slider for the bounce,
//     a Pin for the pitch, each body's mass and pitch inertia);
//   - the suspensions: one CarSuspension force element (primary between
//     each wheel set's platen and its axle box, secondary between each
//     bogie and its pivot on the body);
//   - one HydraulicActuator (Eq. 13, its own p_L) per table, pushing its
//     platen, on the fast path of the held command (no force reads u).

#include <Simbody.h>

#include <memory>
#include <vector>

#include "SimbodyCar.h"
#include "controllers/loop/SampledLoop.h"
#include "forces/HydraulicActuator.h"
#include "models/Parameters.h"

namespace vrths {

class SimbodyCarPlant {
public:
    explicit SimbodyCarPlant(const PlantParams& params);
    SimbodyCarPlant(const SimbodyCarPlant&) = delete;
    SimbodyCarPlant& operator=(const SimbodyCarPlant&) = delete;

    SimTK::MultibodySystem& updSystem() { return m_system; }
    int numTables() const { return int(m_platens.size()); }
    const HydraulicActuator& getActuator(int table) const { return *m_actuators[size_t(table)]; }

    /// The default state at rest (p_L = 0, u = 0), pressures' error weights set.
    SimTK::State makeInitialState();
    /// True plant quantities: table 1 in the scalar fields, tables 2..N in
    /// otherTables, the car's q and q'' as x_masses, a_masses
    /// (models/Specimen.h order); realized through Acceleration.
    PlantSample sample(const SimTK::State& state) const;
    /// Holds each table's command u[j].
    void setCommands(SimTK::State& state, const std::vector<double>& u) const;
    /// Valve-clamped derivative evaluations, all tables.
    long clampedEvaluations() const;

private:
    PlantParams m_params;
    SimTK::MultibodySystem m_system;
    SimTK::SimbodyMatterSubsystem m_matter;
    SimTK::GeneralForceSubsystem m_forces;
    std::vector<SimTK::MobilizedBody::Slider> m_platens;
    std::unique_ptr<SimbodyCar> m_car;
    std::vector<const HydraulicActuator*> m_actuators;  // owned by their Force::Custom
};

}  // namespace vrths
