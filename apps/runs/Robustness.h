#pragma once
// The robustness study: a table controller at its NOMINAL design on N
// perturbed plants (the chirp test, the vehicle-bridge run compared with
// the standard model of the same perturbed vehicle, or the RTHS benchmark's
// seismic case with its J1-J9); the perturbations and the statistics:
// docs/SWEEPS.md, "Robustness to plant uncertainty".
// Nothing is printed; progress goes to the callback. Outputs (RunOutput::dir
// set): config.ini, robustness.csv (one row per draw), robustness.json.

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "Run.h"
#include "RunDefaults.h"
#include "models/BenchmarkCriteria.h"
#include "models/SafetyParams.h"

namespace vrths {

/// Median, mean, 95th percentile and worst of a metric over the completed draws.
struct RobustnessSummary {
    double median = NAN, p95 = NAN, worst = NAN, mean = NAN;
};

/// One metric's row of the robustness table.
struct RobustnessRow {
    const char* key;    ///< its field in robustness.json
    const char* label;  ///< with its unit
    double nominal;     ///< on the nominal plant
    RobustnessSummary s;
};

/// One draw: its plant and what its run gave (a row of robustness.csv).
struct RobustnessDraw {
    long sample = 0;                   ///< the draw's number (1..N; 0 is the nominal plant)
    PlantParams plant;                 ///< the simulated plant
    RunStatus status = RunStatus::Ok;  ///< Ok, Interlock, Failed (an interrupted draw is not kept)
    std::string limit;                 ///< why it stopped ("standard:" + reason: the standard model's run)
    TrackingErrors errors;             ///< J1-J3 of x_table against x_ref
    double wheelNrms = NAN, wheelPeak = NAN;  ///< vbi: the wheel-set errors against the standard model [%]
    BenchmarkCriteria benchmark{NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN};  ///< seismic: J1-J9
};

struct RobustnessResult {
    RunStatus status = RunStatus::Ok;          ///< Ok or Interrupted
    CaseCommand runCase = CaseCommand::Chirp;  ///< chirp, vbi or seismic
    std::string controller, engine;
    bool specimen = true;
    unsigned long seed = 1;
    SpreadParams spreads;
    long draws = 0;  ///< draws reported (all requested unless interrupted)
    long trips = 0;  ///< draws an interlock stopped
    std::map<std::string, long> tripReasons;
    std::vector<RobustnessRow> rows;
    /// Every draw reported, in order: robustness.csv's rows.
    std::vector<RobustnessDraw> table;
    std::vector<std::string> massNames;  ///< the sprung masses, bottom up (the table's per-mass columns)
    int carTables = 0;                   ///< the car's tables (0: the quarter vehicle or none)
    bool spring = false;                 ///< specimen = spring (its k_e, c_e columns)
    bool benchmarkActuator = false;      ///< actuator.model = benchmark (its beta1, beta2, a3 columns)
    double wallSeconds = 0;
    JsonObject summary;  ///< robustness.json
    std::vector<std::string> warnings;
    ExitStatus exitStatus() const { return exitStatusFor(status); }
};

/// The numeric columns of the table after sample, status and limit, in
/// robustness.csv's order: the plant (the table's: bulk_modulus ..
/// valve_gain, or benchmark_beta1, benchmark_beta2, benchmark_a3, the car's
/// each with "_<table>" then its car.* parameters; the
/// specimen's: wheel_mass ... damping_<mass>, or spring_stiffness,
/// spring_damping), then J1_delay_ms, J2_nrms_percent, J3_peak_percent and,
/// for vbi, the wheel-set errors; for the seismic case J1 ... J9 instead.
std::vector<std::string> robustnessColumns(const RobustnessResult& r);
/// A draw's values of robustnessColumns(r), in that order.
std::vector<double> robustnessValues(const RobustnessResult& r, const RobustnessDraw& draw);

/// Draw `sample` (>= 1) of the perturbed plants around `nominal` (the law
/// and the order of the draws in Robustness.cpp and docs/SWEEPS.md: Eq. 13's
/// table and the vehicle uniform within the spreads, the benchmark's
/// actuator and spring normal as the benchmark draws them; the car's tables
/// each on its own, in PlantParams::perTable or perTableBenchmark); depends
/// only on seed and sample.
PlantParams perturbedPlant(const PlantParams& nominal, const SpreadParams& spreads, unsigned long seed,
                           long sample);

/// The q-quantile (0..1) of ascending values, linear between order
/// statistics; NaN when empty. +inf values are allowed (a quantile that
/// reaches one is +inf).
double quantileOfSorted(const std::vector<double>& sorted, double q);

/// Runs the nominal plant and `samples` (1..kMaxRobustnessSamples,
/// RunDefaults.h) perturbed plants of the case `runCase` configured by cfg
/// (the engine as configured; the seismic case's cfg as `vrths seismic`
/// reads it, each draw the whole loop on its plant, its J1-J9).
/// progress(i, n) after each draw. Throws ConfigError on bad input before
/// writing anything.
RobustnessResult runRobustness(const Config& cfg, CaseCommand runCase, long samples,
                               const RunOutput& out = {},
                               const std::function<void(long, long)>& progress = {});

}  // namespace vrths
