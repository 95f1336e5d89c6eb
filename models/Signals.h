#pragma once
// The plain data that crosses the sampled loop at a sample instant t_k:
// the true plant quantities an engine reads (PlantSample), the sensor
// readings a controller and a reference source see (Measurement), the
// reference source interface (ReferenceSource) and the named internal
// signals recorded as extra time-series columns. Nothing here knows a
// controller law, an engine or Simbody, so the bridge substructure (a
// reference source) and the loop share it from the bottom layer.

#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace vrths {

/// Sensor readings at one sample instant (SI units).
struct Measurement {
    double t = 0;           ///< sample time [s]
    double x_table = 0;     ///< platen displacement (LVDT) [m]
    double a_table = 0;     ///< platen acceleration [m/s^2]
    double F_actuator = 0;  ///< actuator force A_p*p_L (load cell) [N]
    /// Accelerations of the sprung masses, wheel set upward (bogie, car body
    /// for Tab. 1); empty for a bare table [m/s^2].
    std::vector<double> a_masses;
};

using NamedSignals = std::vector<std::pair<std::string, double>>;

/// The names of a list of named signals.
inline std::vector<std::string> signalNamesOf(const NamedSignals& signals) {
    std::vector<std::string> names;
    for (const auto& s : signals) names.push_back(s.first);
    return names;
}

/// Copies the n values of a list of named signals to out; throws
/// std::logic_error when the list does not hold n signals.
inline void copySignalValues(const NamedSignals& signals, double* out, size_t n) {
    if (signals.size() != n) throw std::logic_error("signals: the number of signals changed during the run");
    for (size_t i = 0; i < n; ++i) out[i] = signals[i].second;
}

/// One table's true quantities at a sample instant.
struct TableSample {
    double x_table = 0, v_table = 0, a_table = 0;  // platen [m, m/s, m/s^2]
    double p_load = 0;                             // load pressure p_L [Pa]
    double F_actuator = 0;                         // A_p*p_L [N]
    bool valveSaturated = false;                   // sqrt argument <= 0 now
};

/// True plant quantities at a sample instant, read by an engine.
struct PlantSample {
    double t = 0;
    /// Every table's quantities, table 0 first (one table for the quarter
    /// vehicle's plant; the car's 1, 2 or 4).
    std::vector<TableSample> tables = std::vector<TableSample>(1);
    /// The specimen's coordinates and their accelerations: the quarter
    /// vehicle's sprung masses (wheel upward), or the car's q and q''
    /// (models/Specimen.h: z_c, theta_c, z_t1, theta_t1, z_t2, theta_t2).
    std::vector<double> x_masses, a_masses;
    /// Further named plant quantities an engine reports (recorded as columns).
    std::vector<std::pair<std::string, double>> extras;

    size_t numTables() const { return tables.size(); }
    /// Table j (0-based).
    const TableSample& table(size_t j = 0) const { return tables[j]; }
    TableSample& table(size_t j = 0) { return tables[j]; }
};

/// Source of the reference x_r[k] sent to the table controller; with
/// several tables (the car), of every table's reference (references()).
class ReferenceSource {
public:
    virtual ~ReferenceSource() = default;
    virtual double reference(long k, double t, const Measurement& y) = 0;
    /// Tables this source gives references to (1: reference() is the one).
    virtual size_t channels() const { return 1; }
    /// x_r[k] of every table j < channels() from every table's readings
    /// y[j] (each table's own sensors). Default: the one reference().
    virtual void references(long k, double t, const Measurement* y, double* xr) {
        xr[0] = reference(k, t, y[0]);
    }
    /// Named signals of the last reference() call (recorded as columns; the
    /// same names at every sample).
    virtual std::vector<std::pair<std::string, double>> signals() const { return {}; }
    /// Their names, read once (as Controller::signalNames).
    virtual std::vector<std::string> signalNames() const { return signalNamesOf(signals()); }
    /// Their values into out[0..n) after every reference() call (as Controller::signalValues).
    virtual void signalValues(double* out, size_t n) const { copySignalValues(signals(), out, n); }
    /// Preview of the KNOWN component of the reference (docs/CONTROLLERS.md):
    /// out[j], j = 0..n-1, is the part of x_r at the sample t + j T_s [s]
    /// that is fixed before the run reaches it (in a vehicle-bridge run the
    /// track irregularity under the wheel at the target's instant: the track
    /// is measured, the speed known); never anything that depends on the
    /// plant's or the numerical substructure's response. out[0] is the known
    /// part of the current x_r[k] (t = t_k). Returns the number of values
    /// written, 0 when the reference has no known component (the default).
    /// Const and repeatable: a controller may call it at every update.
    virtual size_t previewKnown(double t, double* out, size_t n) const { return 0; }
    /// previewKnown of table j's reference (several tables); default: table
    /// 0's is previewKnown, the others have none.
    virtual size_t previewKnownOf(size_t channel, double t, double* out, size_t n) const {
        return channel == 0 ? previewKnown(t, out, n) : 0;
    }
};

/// One table's view of a several-table reference source: its reference and
/// preview are channel j's (how a decentralized controller of table j
/// attaches the preview of its own table).
class ChannelReference : public ReferenceSource {
public:
    ChannelReference(const ReferenceSource& source, size_t channel) : m_source(&source), m_channel(channel) {}
    /// Not a source of its own: the loop asks the source it views.
    double reference(long, double, const Measurement&) override {
        throw std::logic_error("ChannelReference: a view for the preview only");
    }
    size_t previewKnown(double t, double* out, size_t n) const override {
        return m_source->previewKnownOf(m_channel, t, out, n);
    }

private:
    const ReferenceSource* m_source;
    size_t m_channel;
};

/// A controller that uses the preview implements this beside Controller;
/// the sampled loop attaches its reference source once, before sample 0
/// (found by dynamic_cast, so Controller's interface is unchanged).
class ReferencePreviewUser {
public:
    virtual ~ReferencePreviewUser() = default;
    /// The reference source of the run (outlives the run's updates).
    virtual void attachPreview(const ReferenceSource& source) = 0;
};

}  // namespace vrths
