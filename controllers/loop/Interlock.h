#pragma once
// Interlock: the limit detectors of the sampled loop, one engine-independent
// check per sample. Like a laboratory controller's limit detectors,
// they watch the TRUE plant quantities (PlantSample: x_table, v_table,
// F_actuator, p_load, the sprung masses' accelerations, the valve state) and
// the reference of the same sample, not the controller's feedback sensors: a
// dropped, stuck or quantized feedback channel (faults.*) cannot hide a
// limit.
//
// At sample k, in this order (the first violated check is the reason; with
// several tables each table's checks in table order, the quantities named
// by their columns, x_table_2 ...):
//   numerical.non_finite            any plant quantity NaN or Inf
//   limits.stroke                   |x_table|           > limits.stroke
//   limits.velocity                 |v_table|           > limits.velocity
//   limits.force                    |F_actuator|        > limits.force
//   limits.pressure                 |p_load|            > limits.pressure
//   limits.tracking_error           |x_table - x_ref|   > limits.tracking_error
//   limits.specimen_acceleration    |a_<mass>|          > limits.specimen_acceleration
//                                   (the car: at the centres of its body and
//                                   bogies, a_carbody, a_bogie_1, a_bogie_2)
//   limits.valve_saturation_samples the valve clamped (valve_saturated) at more
//                                   than n consecutive samples up to this one,
//                                   n = limits.valve_saturation_samples
// A threshold of 0 disables that check; non-finite values always trip.
// The sampled loop reports further reasons of its own (numerical.non_finite
// for a controller's command, controller.error, reference.error) and the
// engines report numerical.integrator; all share LoopStop.

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "models/RunStatus.h"
#include "models/SafetyParams.h"

namespace vrths {

struct PlantSample;

/// The column names of a loop's quantities: a table's ("x_table", or
/// "x_table_j" when the tables are numbered: the car, on any number of
/// tables), the specimen's coordinates and their accelerations.
struct LoopColumns {
    bool numbered = false;  ///< tables' columns end in _j, j = 1..N
    std::vector<std::string> displacements, accelerations;
    /// The column of a table's quantity ("x_table", "x_table_2").
    std::string table(const std::string& quantity, size_t j) const {
        return numbered ? quantity + "_" + std::to_string(j + 1) : quantity;
    }
    /// The quarter vehicle's: x_<mass>, a_<mass>, tables unnumbered.
    static LoopColumns quarter(const std::vector<std::string>& massNames) {
        LoopColumns c;
        for (const auto& n : massNames) {
            c.displacements.push_back("x_" + n);
            c.accelerations.push_back("a_" + n);
        }
        return c;
    }
};

/// Why and where a run stopped early.
struct LoopStop {
    RunStatus status = RunStatus::Interlock;  ///< Interlock or Interrupted
    std::string reason;    ///< limits.* key, numerical.*, controller.error, reference.error, SIGINT, SIGTERM
    std::string quantity;  ///< the quantity that tripped (a time-series column name), if any
    long sample = -1;      ///< k of the last recorded sample (the trip sample)
    double time = 0;       ///< t_k [s]
    double value = std::numeric_limits<double>::quiet_NaN();      ///< the quantity's value (signed)
    double threshold = std::numeric_limits<double>::quiet_NaN();  ///< the limit it exceeded
    std::string message;                                          ///< one line for people
};

class Interlock {
public:
    explicit Interlock(const LimitParams& limits = LimitParams::disabled()) : m_limits(limits) {}

    /// Checks sample k (true plant quantities s of every table, their
    /// references x_ref[j]); the trip if a check fails. The columns name
    /// the quantities in the reasons; the specimen accelerations checked are
    /// those whose column starts with "a_".
    std::optional<LoopStop> check(long k, const PlantSample& s, const double* x_ref,
                                  const LoopColumns& columns);

    const LimitParams& limits() const { return m_limits; }

private:
    LimitParams m_limits;
    std::vector<long> m_saturatedRun;  // consecutive samples with each table's valve clamped
};

/// Formats a trip as one line ("limits.stroke: x_table = 0.1001 exceeds 0.1 at t = 1.234 s").
std::string describeStop(const LoopStop& stop);

}  // namespace vrths
