#pragma once
// SubstructureLink: the numerical substructure's end of a vrths link
// (`vrths vbi --link udp://HOST:PORT`, docs/LINK.md). It asks a table for a
// session (HELLO, sent every 0.1 s until the table answers, for at most
// link.timeout), then for each sample receives the table's measurements
// and sends back the target the substructure computed from them. The
// substructure (the bridge's ReferenceSource, one reference channel per
// table) is driven by apps/runs/LinkRuns.h exactly as the sampled loop
// drives it in process.
//
// next(k) waits for MEASUREMENT k. A measurement of the sample last
// answered again (the table's resend: our target was lost) is answered with
// the same target again (counted `resent`); one of an earlier sample is
// stale; a later one is, in realtime mode, the table having moved on (the
// samples between are lost: the driver computes them on the last
// measurement), and in lockstep out of order. A measurement with a value
// not finite or out of its channel's range (badMeasurementOf, LinkSession.h)
// stops the run (the driver's interlock link.bad_measurement, exit 3). BYE
// ends the run; no accepted message for link.timeout is the watchdog (the
// driver stops, exit 3).

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "LinkChannel.h"
#include "LinkParams.h"
#include "LinkSession.h"
#include "models/Json.h"

namespace vrths {

/// What the substructure's end does with one message from the table that
/// its LinkInbox screened (problem None) while it waits for the measurements
/// of sample `expected`, having answered sample `answered` last (-1: none
/// yet). The acceptance logic of SubstructureLink::next without a socket
/// (tests/fuzz/fuzz_link_session.cpp drives it): what it takes it accepts
/// (inbox.accept at `now`), what it refuses it counts, and then nothing else
/// changes.
struct SubstructureVerdict {
    enum class Action {
        Measurement,  ///< the measurements to compute on: sample `expected` (realtime: or a later one)
        Resend,       ///< the measurements of the sample answered last again: its target was lost
        Bye,          ///< the table ended the run
        Bad,          ///< a value not finite or out of range (counted bad_measurements): the run stops
        Drop,         ///< counted (malformed, stale, out_of_order, unexpected) and dropped
    };
    Action action = Action::Drop;
    std::optional<BadMeasurement> bad;  ///< Bad: which value
};
SubstructureVerdict judgeAtSubstructure(LinkInbox& inbox, const LinkSession& session, const LinkMessage& m,
                                        long expected, long answered, double now);

class SubstructureLink {
public:
    SubstructureLink(Endpoint table, const LinkParams& params);

    /// The handshake. Throws ConfigError (key specimen or tables, both
    /// sides' values) when the table refuses another specimen or number of
    /// tables; std::runtime_error with the table's reason when it refuses
    /// otherwise, when it answers in another protocol version, or when no
    /// table answers within link.timeout.
    void connect(const LinkSession& wanted);
    const LinkSession& session() const { return m_session; }

    struct Next {
        enum class Kind { Measurement, Bye, Timeout, BadMeasurement } kind = Kind::Timeout;
        long sample = -1;
        std::optional<BadMeasurement> bad;       ///< BadMeasurement: the value refused
        std::vector<double> values;              ///< Measurement: the agreed channels
        std::map<std::string, std::string> bye;  ///< Bye: status, message
        double silentFor = 0;                    ///< Timeout: since the table's last good message [s]
    };
    /// The measurements of sample `expected` (or, realtime, of a later one).
    Next next(long expected);
    /// Sends sample k's target (and keeps it to send again).
    void sendTarget(long k, const std::vector<double>& values);
    /// After the last target: waits for the table's BYE (answering a resend
    /// of the last measurement) for at most link.timeout; true when it came.
    bool awaitBye();
    /// Tells the table this side stopped (BYE with the status).
    void bye(const std::string& status, const std::string& message);

    JsonObject metrics() const;
    LinkCounts& counts() { return m_channel.counts(); }

private:
    /// A good message while waiting: true when it is what the caller waits for (filled into out).
    bool handle(const LinkMessage& m, long expected, Next& out);

    Endpoint m_table;
    LinkParams m_params;
    LinkChannel m_channel;
    LinkSession m_session;
    long m_answered = -1;  // the last sample whose target was sent
    std::vector<double> m_lastTarget;
};

}  // namespace vrths
