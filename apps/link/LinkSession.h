#pragma once
// What both sides of a link share (docs/LINK.md): the measurement channels a
// table offers and their mapping to each table's Measurement, the session
// the handshake agrees on (specimen, tables, mode, rate, samples, the two
// channel lists), and the counts of what came in wrong, late or not at all.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "LinkParams.h"
#include "LinkProtocol.h"
#include "models/Json.h"
#include "models/Signals.h"

namespace vrths {

/// What stands on the tables a link carries, and so what they measure: the
/// specimen (quarter, car, off), its tables, and the sprung masses whose
/// accelerations the quarter vehicle's one table measures. The car's
/// tables' channels are numbered (x_table_meas_1 ..., as its columns), the
/// quarter's and the bare table's are not.
struct LinkTables {
    std::string specimen = "quarter";
    size_t tables = 1;
    std::vector<std::string> massNames;  ///< the quarter's sprung masses (empty for the car)
    bool numbered() const { return specimen == "car"; }
};

/// The channels a table with these sprung masses measures, in this order:
/// t, x_table_meas, a_table_meas, F_actuator_meas, a_<mass>_meas (the
/// timeseries.csv names of its sensor readings; t is t_k).
std::vector<std::string> measurementChannels(const std::vector<std::string>& massNames);
/// The channels the tables measure: one table's as above, the car's T
/// tables' t, x_table_meas_1..T, a_table_meas_1..T, F_actuator_meas_1..T.
std::vector<std::string> measurementChannelsOf(const LinkTables& tables);

/// A list of measurement channels (a subset of measurementChannels, in any
/// order) read from and written into each table's Measurement.
class MeasurementChannels {
public:
    /// std::invalid_argument naming the first channel the tables do not measure.
    MeasurementChannels(const std::vector<std::string>& channels, const LinkTables& tables);
    MeasurementChannels(const std::vector<std::string>& channels, const std::vector<std::string>& massNames)
        : MeasurementChannels(channels, LinkTables{"quarter", 1, massNames}) {}
    size_t size() const { return m_fields.size(); }
    /// From y[0..tables) (t from y[0]).
    void encode(const Measurement* y, double* out) const;
    void encode(const Measurement& y, double* out) const { encode(&y, out); }
    /// The channels' values into y[0..tables) (each y.a_masses sized for
    /// every mass; t into every table's); a channel not in the list keeps y's value.
    void decode(const double* in, Measurement* y) const;
    void decode(const double* in, Measurement& y) const { decode(in, &y); }

private:
    struct Field {
        size_t table;
        int quantity;  // -1 t, -2 x_table, -3 a_table, -4 F_actuator, i >= 0 a_masses[i]
    };
    std::vector<Field> m_fields;
    size_t m_masses = 0, m_tables = 1;
};

/// The bounds of the measurement channels a substructure accepts (docs/LINK.md
/// "Bad numbers"): far beyond any table's travel and any specimen's motion
/// (the default limits are a 0.1 m stroke, 70 kN, 50 m/s^2), so that a value
/// past one is a broken or hostile peer, never a reading.
constexpr double kLinkMaxDisplacement = 10.0;  ///< |x_table_meas| [m]
constexpr double kLinkMaxAcceleration = 1e4;   ///< |a_table_meas|, |a_<mass>_meas| [m/s^2] (about 1000 g)
constexpr double kLinkMaxForce = 1e8;          ///< |F_actuator_meas| [N]

/// A value of a measurement refused: its channel, the value, the bound it
/// broke (t: the sample's time k T_s it must be within T_s / 2 of), and one line.
struct BadMeasurement {
    std::string channel;
    double value = 0;
    double bound = 0;
    std::string text;
};
/// The first value of a measurement of sample k (values in the order of
/// `channels`, T_s [s]) that is not finite or out of its channel's range:
/// t within T_s / 2 of k T_s, the others within the bounds above; none when
/// every value is good.
std::optional<BadMeasurement> badMeasurementOf(const std::vector<std::string>& channels,
                                               const std::vector<double>& values, long sample, double Ts);

/// The session a handshake agrees on.
struct LinkSession {
    std::string specimen = "quarter";  ///< what stands on the tables (quarter, car, off)
    size_t tables = 1;                 ///< the tables: one reference channel each
    LinkMode mode = LinkMode::Lockstep;
    double rateHz = 0;                      ///< control.rate_hz of both sides [Hz]
    long samples = 0;                       ///< samples of the run (last sample + 1)
    std::vector<std::string> measurements;  ///< table -> substructure, per sample
    std::vector<std::string> targets;       ///< substructure -> table: x_ref first, then its recorded signals

    /// The hello's or welcome's fields (role "substructure" or "table").
    Fields fields(const std::string& role) const;
    /// The session of a hello's or welcome's fields; false and why when a
    /// field is missing or does not parse, or a channel list is not a list
    /// of distinct names [A-Za-z0-9_]+ within kLinkMaxChannels.
    static bool read(const std::map<std::string, std::string>& fields, LinkSession& out, std::string& role,
                     std::string& why);
    /// The first difference from `other` as a sentence ("" when equal).
    std::string differenceFrom(const LinkSession& other) const;
    /// The specimen and tables as one phrase: "car on 4 tables", "quarter on 1 table".
    std::string specimenText() const;
    /// The target channels that are the tables' references: x_ref (one
    /// unnumbered table) or x_ref_1..T (the car), the first of `targets`.
    static std::vector<std::string> referenceChannels(const LinkTables& tables);
};

/// The counts metrics.json's "link" object reports.
struct LinkCounts {
    long sent = 0, received = 0;        ///< datagrams
    long oversized = 0, malformed = 0;  ///< refused by decodeMessage
    long wrongVersion = 0;              ///< another protocol version (at the handshake and after)
    long outOfOrder = 0;       ///< a seq not above the last accepted one, or a sample ahead of the run
    long foreign = 0;          ///< from an address other than the peer's
    long unexpected = 0;       ///< well formed, but of a type not expected then
    long stale = 0;            ///< for a sample already past: late, or sent again
    long held = 0;             ///< table, realtime: samples at which the last target was held
    long resent = 0;           ///< sent again (table: measurements after link.resend; substructure: targets)
    long lost = 0;             ///< substructure, realtime: samples computed on the last measurement
    long badMeasurements = 0;  ///< substructure: a measurement not finite or out of range (it stops the run)
    void count(MessageProblem p);
    void addTo(JsonObject& o) const;
};

}  // namespace vrths
