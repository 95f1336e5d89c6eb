#pragma once
// SampledLoop: the engine-independent part of the sampled control loop.
// At each sample instant t_k = k*T_s an engine (Simbody or the Eigen
// reference) hands over the true plant quantities (PlantSample); the loop
//   1. turns them into sensor readings y[k] (adding seeded Gaussian noise
//      when sensors.noise = on) and passes them through the sensor faults
//      (FaultInjector: stuck channel, ADC, dropped samples; off by default),
//   2. asks the reference source for x_r[k] (it may use y[k], e.g. the
//      bridge substructure takes F_I from measured accelerations),
//   3. runs the limit detectors on the true quantities and x_r[k]
//      (Interlock; off unless setLimits) and checks for a stop request
//      (SIGINT/SIGTERM, Interrupt.h),
//   4. asks the controller for u[k] (unless it is busy with an overrunning
//      update) and passes it through the command faults (overrun, delay),
//   5. records one time-series row (and streams it, see streamTo),
// and returns u[k], which the engine holds until t_{k+1} (zero-order hold).
// The engines own the timing; this class owns what happens at a sample.
//
// Several tables (the car on 2 or 4; docs/MODEL.md section 14.5): built with
// a MultiChannelController of N channels, the loop does the same for every
// table at once. Each table has its own sensors (noise seeded per table:
// table 1 draws from run.seed's stream, table j from its own), its own
// faults (sensor faults and delay; faults.overrun_probability is refused for
// several tables by the run API) and its own limit detectors; the reference
// source gives all N references from the N tables' readings; the
// controller returns all N commands (commands()). Every table's columns
// end in _j (x_table_1, ...; also the car on one table), the specimen's
// are named by SpecimenColumns (the car: x_carbody, theta_carbody, ...).
//
// Stopping early. When a limit trips (step 3), the controller's command is
// not a finite number, the controller or the reference source throws, or a
// stop was requested, the loop does what an interlock does: the controller
// is not called, the previous command stays held (recorded as u_cmd of this
// last row), the row is recorded, and stopRequested() turns true. The
// engines check it after every sample and end the run there (the Simbody
// handler sets shouldTerminate, the RK4 loops break), so the recorded rows
// end exactly at the trip sample. An engine that cannot go on (integrator
// failure, non-finite state) reports it with engineFailure(). stop() tells
// why: status "interlock" (reasons in Interlock.h) or "interrupted"; a
// reference source that must end the run (a link's watchdog, a peer that
// ended it) throws LoopStopRequest with its own record (LoopStopRequest.h).
//
// Wall clock. With a pacer (paceWith, SamplePacer.h) each sample first
// waits for its instant on the wall clock, the pacer's columns close the
// row and its check (an overrun with realtime.overrun = stop) is one more
// limit at step 3.

#include <exception>
#include <functional>
#include <memory>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "Faults.h"
#include "Interlock.h"
#include "SamplePacer.h"
#include "controllers/Controller.h"
#include "models/TimeSeries.h"

namespace vrths {

/// Sensors: platen LVDT, platen accelerometer, actuator load cell, one
/// accelerometer per sprung mass; zero-mean Gaussian noise when enabled.
/// Each sample draws three standard normals from the seeded stream, z_x,
/// z_a, z_F in this order, then one per sprung mass: x += sigma_x z_x,
/// a += sigma_a z_a, F += sigma_F z_F (sensors.noise_streams = independent)
/// or F += sigma_F z_x (shared: z_F is drawn and discarded, so the stream,
/// the x, a and masses' noise are the same in both modes, only F's differs).
class SensorModel {
public:
    SensorModel(const SensorParams& params, unsigned long seed);
    Measurement measure(const PlantSample& s) {
        Measurement y;
        measure(s, y);
        return y;
    }
    /// The readings of s's table 0 and sprung masses into y (reusing y's storage).
    void measure(const PlantSample& s, Measurement& y);
    /// One table's readings alone (no specimen accelerometers): the car's tables.
    void measureTable(double t, const TableSample& s, Measurement& y);

private:
    /// The table's x, a and F noise of one sample (the stream order above).
    void addNoise(Measurement& y);

    SensorParams m_p;
    std::mt19937_64 m_rng;
    std::normal_distribution<double> m_normal{0.0, 1.0};
};

/// Seed of table j's sensor noise and faults (j = 0: run.seed itself).
unsigned long tableSeed(unsigned long seed, size_t table);

/// The columns the loop records of its own, in the order of a row: t, each
/// table's x_ref .. F_actuator, the specimen's `masses` coordinates and
/// their accelerations, the readings, valve_saturated, then the fault
/// columns `faults` turns on; not the signals of the reference source and
/// the controller, an engine's extras or a pacer's columns. `quarter`: the
/// one-table layout (its masses' accelerometers are recorded as readings).
std::vector<std::string> loopOwnColumns(const LoopColumns& columns, size_t tables, size_t masses,
                                        bool quarter, const FaultParams& faults);

/// Checks the names of the signals `owner` ("controller", "reference")
/// records as columns beside `recorded`: each a name of controllers/Names.h
/// (a CSV column and an INI word: no ',', quote, blank or line break), none
/// twice, none a name in `recorded`. Throws ConfigError naming the signal.
void checkSignalNames(const std::vector<std::string>& signals, const std::vector<std::string>& recorded,
                      const std::string& owner);

class SampledLoop {
public:
    /// The one table of the quarter vehicle (or the bare table). A
    /// controller that is also a ReferencePreviewUser gets `reference`
    /// attached here (Signals.h).
    SampledLoop(Controller& controller, ReferenceSource& reference, const SensorParams& sensors,
                unsigned long seed, std::vector<std::string> massNames);
    /// controller.channels() tables, the specimen's columns named by
    /// `specimen`; reference.channels() must match. specimen.numbered: the
    /// tables' columns end in _j (the car, on any number of tables);
    /// otherwise the one-table layout of the constructor above (one table,
    /// the specimen's accelerometers are readings: the quarter vehicle).
    SampledLoop(MultiChannelController& controller, ReferenceSource& reference, const SensorParams& sensors,
                unsigned long seed, LoopColumns specimen);

    /// Limit detectors (default: every limit off; the numerical checks stay on).
    void setLimits(const LimitParams& limits) { m_interlock = Interlock(limits); }
    /// Fault injection (default: none). Scales the sensor noise by
    /// faults.noise_scale; the faults draw from their own stream of `seed`.
    void setFaults(const FaultParams& faults);
    /// Also stream every recorded row to `stream` (header at the first row).
    void streamTo(CsvStream* stream) { m_stream = stream; }
    /// Waits until the stream has written every recorded row (an engine
    /// calls it at the end of its run, inside its timing: the stream formats
    /// and writes on a thread of its own). Throws on a write error.
    void flushStream() {
        if (m_stream) m_stream->flush();
    }
    /// Paces the samples on a wall clock (default: none, as fast as the CPU
    /// allows): SamplePacer.h's contract; its columns follow the fault
    /// columns. Call before the first sample; the pacer outlives the run.
    void paceWith(SamplePacer* pacer) { m_pacer = pacer; }
    /// Storage hint: the run records about `rows` rows (an engine calls it
    /// with lastSample + 1 before the first sample).
    void reserveRows(long rows) { m_rowsHint = rows > 0 ? size_t(rows) : 0; }

    /// Called with (series, first row, row count) for each window of rows.
    using WindowCallback = std::function<void(const TimeSeries&, size_t, size_t)>;
    /// Windows of `rows` rows (> 0): after the last row of each window the
    /// loop calls onWindow on it, from the sampling thread, before the next
    /// sample; endWindows() hands over the last, partial window. keepRows =
    /// false drops a window's rows once it has been handed over, so a long
    /// run holds at most one window in memory (the stream still gets every
    /// row; series() then holds the current window only). Call before the
    /// first sample.
    void setWindows(size_t rows, bool keepRows, WindowCallback onWindow);
    /// Hands over the rows recorded since the last full window (if any).
    void endWindows();

    /// Runs sample k on the true plant quantities s; returns u[k] to hold
    /// (table 1's; every table's: commands()).
    double onSample(long k, const PlantSample& s);
    /// The commands of every table to hold after the last onSample.
    const std::vector<double>& commands() const { return m_held; }
    /// The number of tables.
    size_t tables() const { return m_tables; }

    /// True once the run must end (after the sample that tripped).
    bool stopRequested() const { return m_stop.has_value(); }
    /// Why the run ended early, if it did.
    const std::optional<LoopStop>& stop() const { return m_stop; }
    /// A signal name refused when the first sample's columns were made
    /// (checkSignalNames; no row is recorded then and the run stops at
    /// once): the caller rethrows it after the engine returned, as bad input.
    std::exception_ptr refusal() const { return m_refusal; }
    /// An engine reports that it cannot go on at time t (reason
    /// numerical.integrator or numerical.non_finite): status interlock, the
    /// message "<reason>: <message> at t = <t> s" (the shape of every stop's,
    /// describeStop). Ignored after a stop.
    void engineFailure(double t, const std::string& reason, const std::string& message);

    /// The recorded rows (all of them, or the current window: setWindows).
    const TimeSeries& series() const { return m_series; }
    /// Number of samples recorded since the start (also rows no longer held).
    long samples() const { return m_recorded; }
    long valveSaturatedSamples() const { return m_saturated; }
    long droppedSamples() const { return m_droppedCount; }
    long overruns() const { return m_overrunCount; }
    /// Called after every sample with (k, t); used for progress display.
    std::function<void(long, double)> progress;

private:
    SampledLoop(std::unique_ptr<DecentralizedController> single, ReferenceSource& reference,
                const SensorParams& sensors, unsigned long seed, LoopColumns specimen);
    void makeColumns(const PlantSample& s);
    void record(const PlantSample& s);
    void setStop(LoopStop stop);
    std::unique_ptr<DecentralizedController> m_single;  // the one-table constructor's adapter
    MultiChannelController& m_controller;
    ReferenceSource& m_reference;
    size_t m_tables;
    SensorParams m_sensorParams;
    unsigned long m_seed;
    std::vector<SensorModel> m_sensors;   // per table
    std::vector<FaultInjector> m_faults;  // per table
    Interlock m_interlock;
    LoopColumns m_columns;
    bool m_quarter;  // the one-table layout (the quarter vehicle's accelerometers are sensors)
    TimeSeries m_series;
    CsvStream* m_stream = nullptr;
    std::vector<double> m_row;  // the row being recorded, one value per column
    size_t m_rowsHint = 0;
    long m_recorded = 0;       // rows recorded since the start
    size_t m_windowRows = 0;   // 0: no windows
    size_t m_windowFirst = 0;  // first row (in m_series) of the current window
    bool m_keepRows = true;
    WindowCallback m_onWindow;
    size_t m_referenceSignals = 0, m_controllerSignals = 0;  // numbers of their columns
    SamplePacer* m_pacer = nullptr;
    size_t m_pacerColumns = 0;
    std::vector<Measurement> m_measured;  // each table's readings of this sample (storage reused)
    std::vector<double> m_xref;           // x_r[k] of each table
    std::vector<double> m_output;         // c[k] of the controller's last update, each table
    std::vector<double> m_update;         // the update's outputs before they are checked (storage reused)
    long m_saturated = 0;
    long m_droppedCount = 0;
    long m_overrunCount = 0;
    std::vector<double> m_held;  // commands applied over the last period (0 before the first)
    std::optional<LoopStop> m_stop;
    std::exception_ptr m_refusal;
};

}  // namespace vrths
