#pragma once
// TableLink: the transfer system's end of a vrths link (`vrths serve`): a
// ReferenceSource for the table's sampled loop whose reference comes from a
// numerical substructure in another process (`vrths vbi --link`, or a
// laboratory's own program speaking docs/LINK.md). Neither the table's
// controller nor the loop knows: at sample k the loop hands over every
// table's y_j[k] and gets every table's x_r,j[k] back, as from the bridge
// substructure in process. One reference channel per table (channels():
// 1 for the quarter vehicle and the bare table, T for the car on T tables).
//
// Per sample k (references(k, t, y, xr)):
//   sends MEASUREMENT k (the agreed channels of y_j[k]) and waits for TARGET k:
//   lockstep  as long as it takes, sending MEASUREMENT k again every
//             link.resend (a lost datagram); exact: the run equals the
//             in-process run bit for bit;
//   realtime  at most link.wait * T_s; a target not there by then is late:
//             the last target is held (counted `held`), the late one dropped
//             when it comes (`stale`);
//   returns the target's first T values as x_r,j[k]; its other values are
//   the reference's signals (recorded columns, the substructure's own names).
// The handshake: a hello for another specimen or number of tables is
// refused (REFUSE naming both) and ends accept() with a ConfigError, so
// that neither side runs a sample; any other hello it cannot serve is
// refused and it waits on.
// A target with a value not finite, or an x_ref beyond the link's bound
// (kLinkMaxDisplacement, LinkSession.h), is refused as the substructure
// refuses a bad measurement: counted bad_measurements, the last good target
// ramped to rest, interlock link.bad_measurement (exit 3, data kept).
// Only a message it takes (the target of sample k, a BYE, a HELLO again)
// moves the peer's last seq and the watchdog's clock on (LinkInbox); one it
// drops (stale, ahead, of the wrong count) changes nothing but its count.
// Watchdog. No accepted message from the substructure for link.timeout, or its
// BYE: the target is held at its last value and ramped linearly to 0 (rest)
// over link.ramp_time (each table's), then the run stops (LoopStopRequest: interlock
// link.timeout or link.peer_stopped at the ramp's last sample, exit 3, data
// kept). Everything that comes in wrong is counted and dropped (LinkChannel).

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "DurationHistogram.h"
#include "LinkChannel.h"
#include "LinkParams.h"
#include "LinkSession.h"
#include "RestRamp.h"
#include "models/Json.h"
#include "models/RunStatus.h"
#include "models/Signals.h"

namespace vrths {

class TableLink : public ReferenceSource {
public:
    /// What the table side offers: its rate, its samples, its specimen and
    /// tables (their sensors), and the names its own recorded columns take (a
    /// target channel may not reuse one).
    struct Offer {
        double rateHz = 0;
        long samples = 0;
        LinkTables tables;
        std::vector<std::string> reservedNames;
    };

    /// Binds the endpoint (udp://HOST:PORT; port 0: a free one). Throws
    /// std::runtime_error when it cannot.
    TableLink(Endpoint listen, const LinkParams& params, Offer offer);

    /// The bound endpoint (`listening on ` + text()).
    const Endpoint& endpoint() const { return m_endpoint; }
    /// Waits for a substructure's HELLO and answers WELCOME; a HELLO it
    /// cannot accept (another protocol version, mode, rate or run length, a
    /// channel it does not measure) is answered with REFUSE and the reason,
    /// counted, and it waits on. One for another specimen or number of
    /// tables is refused and throws ConfigError (key specimen or tables,
    /// both sides' values). Returns false when stopWaiting() (asked every
    /// 0.2 s) says so.
    bool accept(const std::function<bool()>& stopWaiting);
    const LinkSession& session() const { return m_session; }

    size_t channels() const override { return m_offer.tables.tables; }
    /// One table's x_r[k] (channels() = 1).
    double reference(long k, double t, const Measurement& y) override;
    void references(long k, double t, const Measurement* y, double* xr) override;
    std::vector<std::string> signalNames() const override;
    void signalValues(double* out, size_t n) const override;

    /// The known part of the references (ReferenceSource::previewKnownOf: the
    /// track ahead, fixed before the run reaches it) comes from `source`, a
    /// copy of the case's bridge substructure on the table's side that is
    /// asked for nothing else (none: no preview). The track is measured and
    /// the speed known, so a preview controller of the table needs no
    /// message of the substructure's for it, and runs as in process.
    void setPreview(const ReferenceSource* source) { m_preview = source; }
    const ReferenceSource* preview() const { return m_preview; }
    size_t previewKnown(double t, double* out, size_t n) const override {
        return m_preview ? m_preview->previewKnown(t, out, n) : 0;
    }
    size_t previewKnownOf(size_t channel, double t, double* out, size_t n) const override {
        return m_preview ? m_preview->previewKnownOf(channel, t, out, n) : 0;
    }

    /// Tells the substructure that the run ended (BYE with the status).
    void finish(RunStatus status, const std::string& message);
    /// metrics.json's "link" object.
    JsonObject metrics() const;

private:
    enum class Handled { Other, Target, PeerStopped, BadTarget };
    /// A message that came while waiting for sample k's target.
    Handled handle(const LinkMessage& m, long k);
    /// Every table's ramped target of sample k into xr; at its end, how long the peer had been silent.
    void ramped(long k, double t, double* xr);
    /// Trips the ramp from the last accepted targets and gives sample k's.
    void trip(long k, double t, const std::string& reason, const std::string& why, double* xr);

    Endpoint m_endpoint;
    LinkParams m_params;
    Offer m_offer;
    LinkChannel m_channel;
    LinkSession m_session;
    std::optional<MeasurementChannels> m_measurements;
    std::vector<double> m_sendBuffer;
    std::vector<double> m_target;  // the last accepted target (zeros before the first)
    size_t m_references = 1;       // its first values: the tables' x_r
    double m_firstSentAt = 0;      // when MEASUREMENT k first left [s]
    DurationHistogram m_roundTrip;
    long m_accepted = 0;         // targets accepted
    RestRamp m_ramp;             // the watchdog's action
    double m_silentAtStop = -1;  // [s] from the peer's last good message to the ramp's end
    std::string m_peerSaid;      // the substructure's BYE message
    std::string m_badSaid;       // what was wrong with a target refused (badTargetOf)
    const ReferenceSource* m_preview = nullptr;
};

}  // namespace vrths
