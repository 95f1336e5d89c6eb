#include "TableLink.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "Pacer.h"
#include "SingleReference.h"
#include "models/Config.h"

namespace vrths {

namespace {

/// Checks a substructure's session against what this table offers; the
/// reason it cannot be served, or "".
std::string refusalOf(const LinkSession& asked, const std::string& role, LinkMode mode,
                      const TableLink::Offer& offer) {
    if (role != "substructure") return "role is " + role + ", this is the table: expected substructure";
    if (asked.mode != mode)
        return std::string("link.mode ") + nameOf(kLinkModes, asked.mode) + " asked, this table runs " +
               nameOf(kLinkModes, mode);
    if (asked.rateHz != offer.rateHz)
        return "control.rate_hz " + formatExact(asked.rateHz) + " asked, this table samples at " +
               formatExact(offer.rateHz);
    if (asked.samples != offer.samples)
        return std::to_string(asked.samples) + " samples asked, this table's run has " +
               std::to_string(offer.samples) + " (give both sides the same vbi keys)";
    try {
        MeasurementChannels(asked.measurements, offer.tables);
    } catch (const std::invalid_argument& e) {
        return std::string(e.what()) + " (it measures " + joinNames(measurementChannelsOf(offer.tables)) +
               ")";
    }
    const std::vector<std::string> references = LinkSession::referenceChannels(offer.tables);
    if (asked.targets.size() < references.size() ||
        !std::equal(references.begin(), references.end(), asked.targets.begin()))
        return "the first target channels must be " + joinNames(references) + " (the tables' references)";
    for (size_t i = references.size(); i < asked.targets.size(); ++i)
        if (std::find(offer.reservedNames.begin(), offer.reservedNames.end(), asked.targets[i]) !=
            offer.reservedNames.end())
            return "target channel " + asked.targets[i] + " is a column of the table's own";
    return "";
}

/// What is wrong with a target's values ("" when nothing): each finite,
/// the references (the first `references`) within the link's displacement bound.
std::string badTargetOf(const LinkMessage& m, const std::vector<std::string>& targets, size_t references) {
    for (size_t i = 0; i < m.values.size(); ++i) {
        const double v = m.values[i];
        const std::string said = (i < references ? targets[i] : "target value " + std::to_string(i)) + " = " +
                                 formatExact(v) + " at sample " + std::to_string(m.sample);
        if (!std::isfinite(v)) return said + ", not a finite number";
        if (i < references && std::fabs(v) > kLinkMaxDisplacement)
            return said + ", beyond the link's bound " + formatExact(kLinkMaxDisplacement) + " m";
    }
    return "";
}

}  // namespace

TableLink::TableLink(Endpoint listen, const LinkParams& params, Offer offer)
    : m_endpoint(std::move(listen)),
      m_params(params),
      m_offer(std::move(offer)),
      m_channel(UdpSocket::bound(m_endpoint)) {}

bool TableLink::accept(const std::function<bool()>& stopWaiting) {
    for (;;) {
        if (stopWaiting && stopWaiting()) return false;
        std::optional<ReceivedDatagram> d = m_channel.receive(0.2);
        if (!d) continue;
        const LinkMessage& m = d->message;
        if (d->problem == MessageProblem::WrongVersion) {
            // A clear error for the peer (the header's first fields are the
            // same in every version); this table waits on for one it speaks.
            m_channel.sendTo(d->from, MessageType::Refuse, -1,
                             fieldsText({{"reason", "link protocol " + d->detail}}));
            continue;
        }
        if (d->problem != MessageProblem::None) continue;
        if (m.type != MessageType::Hello) {
            ++m_channel.counts().unexpected;
            continue;
        }
        std::map<std::string, std::string> fields;
        std::string why, role;
        LinkSession asked;
        if (!parseFields(m.text, fields, why) || !LinkSession::read(fields, asked, role, why)) {
            ++m_channel.counts().malformed;
            m_channel.sendTo(d->from, MessageType::Refuse, -1, fieldsText({{"reason", "hello: " + why}}));
            continue;
        }
        if (role == "substructure" &&
            (asked.specimen != m_offer.tables.specimen || asked.tables != m_offer.tables.tables)) {
            // Not a session that another try could fix: both sides stop before sample 0.
            LinkSession mine;
            mine.specimen = m_offer.tables.specimen;
            mine.tables = m_offer.tables.tables;
            const std::string reason = "the substructure asks for " + asked.specimenText() +
                                       ", this table runs " + mine.specimenText() +
                                       " (give both sides the same --specimen and --tables)";
            m_channel.sendTo(d->from, MessageType::Refuse, -1,
                             fieldsText({{"reason", reason},
                                         {"specimen", mine.specimen},
                                         {"tables", std::to_string(mine.tables)}}));
            const bool specimen = asked.specimen != mine.specimen;
            throw ConfigError(specimen ? "specimen" : "tables",
                              specimen ? mine.specimen : std::to_string(mine.tables), reason);
        }
        const std::string refusal = refusalOf(asked, role, m_params.mode, m_offer);
        if (!refusal.empty()) {
            m_channel.sendTo(d->from, MessageType::Refuse, -1, fieldsText({{"reason", refusal}}));
            continue;
        }
        m_session = asked;
        m_channel.setPeer(d->from, m.seq);
        m_measurements.emplace(m_session.measurements, m_offer.tables);
        m_sendBuffer.assign(m_measurements->size(), 0.0);
        m_target.assign(m_session.targets.size(), 0.0);
        m_references = LinkSession::referenceChannels(m_offer.tables).size();
        m_channel.send(MessageType::Welcome, -1, fieldsText(m_session.fields("table")));
        return true;
    }
}

std::vector<std::string> TableLink::signalNames() const {
    if (m_session.targets.size() < m_references) return {};
    return std::vector<std::string>(m_session.targets.begin() + long(m_references), m_session.targets.end());
}

void TableLink::signalValues(double* out, size_t n) const {
    for (size_t i = 0; i < n && i + m_references < m_target.size(); ++i) out[i] = m_target[i + m_references];
}

TableLink::Handled TableLink::handle(const LinkMessage& m, long k) {
    LinkCounts& c = m_channel.counts();
    switch (m.type) {
        case MessageType::Target:
            if (m.values.size() != m_target.size()) {
                ++c.malformed;  // well formed, but not the agreed channels
            } else if (const std::string bad = badTargetOf(m, m_session.targets, m_references);
                       !bad.empty()) {
                // Whatever its sample: a substructure that sends such a number is broken.
                ++c.badMeasurements;
                m_badSaid = bad;
                return Handled::BadTarget;
            } else if (m.sample == k) {
                m_channel.accept(m);
                m_target = m.values;
                m_roundTrip.add(monotonicSeconds() - m_firstSentAt);
                ++m_accepted;
                return Handled::Target;
            } else if (m.sample < k) {
                ++c.stale;
            } else {
                ++c.outOfOrder;  // a target for a sample the table has not measured yet
            }
            return Handled::Other;
        case MessageType::Bye: {
            m_channel.accept(m);
            std::map<std::string, std::string> f;
            std::string why;
            parseFields(m.text, f, why);
            m_peerSaid = f.count("message") && !f["message"].empty() ? f["message"]
                         : f.count("status")                         ? f["status"]
                                                                     : "";
            return Handled::PeerStopped;
        }
        case MessageType::Hello:
            // It missed our welcome: say it again.
            m_channel.accept(m);
            ++c.resent;
            m_channel.send(MessageType::Welcome, -1, fieldsText(m_session.fields("table")));
            return Handled::Other;
        default:
            ++c.unexpected;
            return Handled::Other;
    }
}

void TableLink::ramped(long k, double t, double* xr) {
    if (m_ramp.endsAt(k)) m_silentAtStop = monotonicSeconds() - m_channel.lastGoodAt();
    m_ramp.step(k, t, xr);
}

void TableLink::trip(long k, double t, const std::string& reason, const std::string& why, double* xr) {
    const std::vector<double> held(m_target.begin(), m_target.begin() + long(m_references));
    m_ramp.trip(k, t, held, m_params.rampTime, 1.0 / m_session.rateHz, reason, why);
    ramped(k, t, xr);
}

double TableLink::reference(long k, double t, const Measurement& y) {
    return singleReference(*this, m_references, "TableLink", k, t, y);
}

void TableLink::references(long k, double t, const Measurement* y, double* xr) {
    if (m_ramp.active()) return ramped(k, t, xr);
    if (!m_measurements) throw std::logic_error("TableLink: reference before accept");
    const auto targets = [&] { std::copy(m_target.begin(), m_target.begin() + long(m_references), xr); };
    m_measurements->encode(y, m_sendBuffer.data());
    m_channel.send(MessageType::Measurement, k, m_sendBuffer);
    const double sent = monotonicSeconds();
    m_firstSentAt = sent;
    const double Ts = 1.0 / m_session.rateHz;
    const bool lockstep = m_params.mode == LinkMode::Lockstep;
    double nextResend = lockstep && m_params.resend > 0 ? sent + m_params.resend : HUGE_VAL;
    const double answerBy = lockstep ? HUGE_VAL : sent + m_params.wait * Ts;
    for (;;) {
        const double now = monotonicSeconds();
        const double watchdog = m_channel.lastGoodAt() + m_params.timeout;
        if (now >= watchdog)
            return trip(k, t, "link.timeout",
                        "no message from the substructure for " + formatExact(m_params.timeout) + " s", xr);
        if (now >= answerBy) {
            ++m_channel.counts().held;
            return targets();
        }
        if (now >= nextResend) {
            m_channel.send(MessageType::Measurement, k, m_sendBuffer);
            ++m_channel.counts().resent;
            nextResend = now + m_params.resend;
        }
        const double wait = std::min({watchdog, answerBy, nextResend}) - now;
        std::optional<LinkMessage> m = m_channel.receiveGood(wait);
        if (!m) continue;
        const Handled h = handle(*m, k);
        if (h == Handled::Target) return targets();
        if (h == Handled::BadTarget) return trip(k, t, "link.bad_measurement", m_badSaid, xr);
        if (h == Handled::PeerStopped)
            return trip(
                k, t, "link.peer_stopped",
                "the substructure stopped" + (m_peerSaid.empty() ? std::string() : " (" + m_peerSaid + ")"),
                xr);
    }
}

void TableLink::finish(RunStatus status, const std::string& message) {
    if (!m_channel.peer()) return;
    m_channel.send(MessageType::Bye, -1, fieldsText({{"status", statusName(status)}, {"message", message}}));
}

JsonObject TableLink::metrics() const {
    JsonObject o;
    o.set("role", "table").set("protocol_version", long(kLinkVersion)).set("endpoint", m_endpoint.text());
    o.set("specimen", m_offer.tables.specimen).set("tables", long(m_offer.tables.tables));
    if (m_channel.peer()) o.set("peer", addressText(*m_channel.peer()));
    o.set("mode", nameOf(kLinkModes, m_params.mode)).set("timeout_s", m_params.timeout);
    o.set("measurements", joinNames(m_session.measurements)).set("targets", joinNames(m_session.targets));
    o.set("targets_accepted", m_accepted);
    m_channel.counts().addTo(o);
    o.set("round_trip_s", m_roundTrip.summary());
    if (m_ramp.active()) {
        JsonObject w = m_ramp.record();
        // The watchdog's own clock: the peer's silence when the table stopped (docs/LINK.md).
        if (m_silentAtStop >= 0) w.set("peer_silent_s", m_silentAtStop);
        o.set("watchdog", w);
    }
    return o;
}

}  // namespace vrths
