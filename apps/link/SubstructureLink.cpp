#include "SubstructureLink.h"

#include <stdexcept>

#include "Pacer.h"
#include "models/Config.h"

namespace vrths {

SubstructureLink::SubstructureLink(Endpoint table, const LinkParams& params)
    : m_table(std::move(table)), m_params(params), m_channel(UdpSocket::client()) {}

void SubstructureLink::connect(const LinkSession& wanted) {
    const std::string hello = fieldsText(wanted.fields("substructure"));
    const double giveUp = monotonicSeconds() + m_params.timeout;
    double nextHello = 0;
    for (;;) {
        const double now = monotonicSeconds();
        if (now >= giveUp)
            throw std::runtime_error("no table answered at " + m_table.text() +
                                     " within link.timeout = " + formatExact(m_params.timeout) + " s");
        if (now >= nextHello) {
            m_channel.sendTo(m_table.address, MessageType::Hello, -1, hello);
            nextHello = now + 0.1;
        }
        std::optional<ReceivedDatagram> d = m_channel.receive(std::min(nextHello, giveUp) - now);
        if (!d || !sameAddress(d->from, m_table.address)) continue;
        if (d->problem == MessageProblem::WrongVersion)
            throw std::runtime_error("the table at " + m_table.text() + " answered in link protocol " +
                                     d->detail);
        if (d->problem != MessageProblem::None) continue;
        const LinkMessage& m = d->message;
        std::map<std::string, std::string> fields;
        std::string why;
        if (m.type == MessageType::Refuse) {
            parseFields(m.text, fields, why);
            // Another specimen or number of tables: bad input on this side as on the table's.
            const std::string specimen = fields.count("specimen") ? fields["specimen"] : wanted.specimen;
            const std::string tables =
                fields.count("tables") ? fields["tables"] : std::to_string(wanted.tables);
            if (specimen != wanted.specimen || tables != std::to_string(wanted.tables)) {
                const bool other = specimen != wanted.specimen;
                throw ConfigError(
                    other ? "specimen" : "tables", other ? wanted.specimen : std::to_string(wanted.tables),
                    "this substructure runs " + wanted.specimenText() + ", the table at " + m_table.text() +
                        " runs " + specimen + " on " + tables + (tables == "1" ? " table" : " tables") +
                        " (give both sides the same --specimen and --tables)");
            }
            throw std::runtime_error("the table at " + m_table.text() + " refused the link: " +
                                     (fields.count("reason") ? fields["reason"] : m.text));
        }
        if (m.type != MessageType::Welcome) {
            ++m_channel.counts().unexpected;
            continue;
        }
        std::string role;
        LinkSession agreed;
        if (!parseFields(m.text, fields, why) || !LinkSession::read(fields, agreed, role, why))
            throw std::runtime_error("the table's welcome does not parse: " + why);
        const std::string difference = agreed.differenceFrom(wanted);
        if (!difference.empty())
            throw std::runtime_error("the table welcomed another session: " + difference);
        m_session = agreed;
        m_channel.setPeer(d->from, m.seq);
        return;
    }
}

SubstructureVerdict judgeAtSubstructure(LinkInbox& inbox, const LinkSession& session, const LinkMessage& m,
                                        long expected, long answered, double now) {
    using Action = SubstructureVerdict::Action;
    LinkCounts& c = inbox.counts();
    SubstructureVerdict v;
    switch (m.type) {
        case MessageType::Measurement:
            if (m.values.size() != session.measurements.size()) {
                ++c.malformed;
                return v;
            }
            // Any measurement of the peer's is checked, whatever its sample: a
            // table that sends such a number is broken.
            v.bad = badMeasurementOf(session.measurements, m.values, long(m.sample), 1.0 / session.rateHz);
            if (v.bad) {
                ++c.badMeasurements;
                v.action = Action::Bad;
                return v;
            }
            if (m.sample == answered && answered >= 0) {
                v.action = Action::Resend;
            } else if (m.sample < expected) {
                ++c.stale;
                return v;
            } else if (m.sample > expected && session.mode == LinkMode::Lockstep) {
                ++c.outOfOrder;
                return v;
            } else {
                v.action = Action::Measurement;
            }
            inbox.accept(m, now);
            return v;
        case MessageType::Bye:
            inbox.accept(m, now);
            v.action = Action::Bye;
            return v;
        default:
            ++c.unexpected;
            return v;
    }
}

bool SubstructureLink::handle(const LinkMessage& m, long expected, Next& out) {
    using Action = SubstructureVerdict::Action;
    const SubstructureVerdict v =
        judgeAtSubstructure(m_channel.inbox(), m_session, m, expected, m_answered, monotonicSeconds());
    switch (v.action) {
        case Action::Measurement:
            out.kind = Next::Kind::Measurement;
            out.sample = long(m.sample);
            out.values = m.values;
            return true;
        case Action::Resend:
            // The table did not get our target: the same one again.
            m_channel.send(MessageType::Target, m_answered, m_lastTarget);
            ++m_channel.counts().resent;
            return false;
        case Action::Bye: {
            std::string why;
            parseFields(m.text, out.bye, why);
            out.kind = Next::Kind::Bye;
            return true;
        }
        case Action::Bad:
            out.kind = Next::Kind::BadMeasurement;
            out.sample = long(m.sample);
            out.bad = v.bad;
            return true;
        case Action::Drop:
            return false;
    }
    return false;
}

SubstructureLink::Next SubstructureLink::next(long expected) {
    Next out;
    for (;;) {
        const double left = m_channel.lastGoodAt() + m_params.timeout - monotonicSeconds();
        if (left <= 0) {
            out.kind = Next::Kind::Timeout;
            out.silentFor = monotonicSeconds() - m_channel.lastGoodAt();
            return out;
        }
        std::optional<LinkMessage> m = m_channel.receiveGood(left);
        if (m && handle(*m, expected, out)) return out;
    }
}

void SubstructureLink::sendTarget(long k, const std::vector<double>& values) {
    m_channel.send(MessageType::Target, k, values);
    m_answered = k;
    m_lastTarget = values;
}

bool SubstructureLink::awaitBye() {
    for (;;) {
        Next out = next(m_answered + 1);
        if (out.kind == Next::Kind::Bye) return true;
        if (out.kind == Next::Kind::Timeout || out.kind == Next::Kind::BadMeasurement) return false;
        ++m_channel.counts().outOfOrder;  // a measurement beyond the agreed run
    }
}

void SubstructureLink::bye(const std::string& status, const std::string& message) {
    if (!m_channel.peer()) return;
    m_channel.send(MessageType::Bye, -1, fieldsText({{"status", status}, {"message", message}}));
}

JsonObject SubstructureLink::metrics() const {
    JsonObject o;
    o.set("role", "substructure").set("protocol_version", long(kLinkVersion)).set("table", m_table.text());
    o.set("specimen", m_session.specimen).set("tables", long(m_session.tables));
    o.set("mode", nameOf(kLinkModes, m_params.mode)).set("timeout_s", m_params.timeout);
    o.set("measurements", joinNames(m_session.measurements)).set("targets", joinNames(m_session.targets));
    m_channel.counts().addTo(o);
    return o;
}

}  // namespace vrths
