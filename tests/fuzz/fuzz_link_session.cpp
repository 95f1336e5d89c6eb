// Fuzz harness of the link as the substructure's end sees it (docs/LINK.md):
// a SEQUENCE of datagrams, each from the table's address or another one, fed
// to the real receiving logic of `vrths vbi --link` without a socket
// (apps/link/LinkChannel.h LinkInbox::screen, then
// apps/link/SubstructureLink.h judgeAtSubstructure, the two steps
// SubstructureLink::next takes for every datagram). The end's own part is
// modelled as SubstructureLink and runSubstructureSide do it: an accepted
// measurement of sample k is answered (the last answered sample is k, the
// next expected k + 1); BYE or a bad measurement ends the run.
//
// Input: byte 0 the session's mode (even: lockstep, odd: realtime), bytes
// 1..4 the seq of the table's welcome (little-endian: wrap-around is reached),
// then datagrams, each [flags: 1 byte, bit 0 another sender][length: 2 bytes
// little-endian][length bytes] (cut at the input's end).
//
// Invariants, after every datagram: nothing throws; every datagram lands in
// exactly one count or is accepted (received = the sum of the counts of what
// was dropped + accepted + bad); an accepted message is of the peer, newer by
// seqNewer than the last accepted one, and a measurement accepted has only
// finite values within the link's bounds (badMeasurementOf) and is for the
// sample expected (lockstep) or a later one (realtime) or the one answered
// last (its resend); a dropped message changes neither the last accepted seq
// nor the watchdog's clock nor the samples expected and answered.
#include <netinet/in.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "FuzzSupport.h"
#include "apps/link/LinkChannel.h"
#include "apps/link/LinkSession.h"
#include "apps/link/SubstructureLink.h"

using namespace vrths;

namespace {

sockaddr_in address(uint16_t port) {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    return a;
}

long sumOfCounts(const LinkCounts& c) {
    return c.oversized + c.malformed + c.wrongVersion + c.outOfOrder + c.foreign + c.unexpected + c.stale +
           c.badMeasurements;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size < 5) return 0;
    LinkSession session;
    session.mode = data[0] % 2 ? LinkMode::Realtime : LinkMode::Lockstep;
    session.rateHz = 1000;
    session.samples = 64;
    session.measurements =
        measurementChannels({"bogie"});  // t, x_table_meas, a_table_meas, F_actuator_meas, a_bogie_meas
    session.targets = {"x_ref"};
    const uint32_t welcomeSeq =
        uint32_t(data[1]) | uint32_t(data[2]) << 8 | uint32_t(data[3]) << 16 | uint32_t(data[4]) << 24;
    const sockaddr_in table = address(40000), other = address(40001);

    LinkInbox inbox;
    inbox.setPeer(table, welcomeSeq, 0.0);
    long expected = 0, answered = -1, accepted = 0;
    size_t at = 5;
    for (int n = 1; at + 3 <= size; ++n) {
        const bool foreign = data[at] & 1;
        size_t length = size_t(data[at + 1]) | size_t(data[at + 2]) << 8;
        at += 3;
        if (length > size - at) length = size - at;
        const unsigned char* bytes = data + at;
        at += length;
        const double now = double(n);

        const LinkCounts before = inbox.counts();
        const std::optional<uint32_t> seqBefore = inbox.lastSeq();
        const double goodBefore = inbox.lastGoodAt();
        std::optional<ReceivedDatagram> d;
        SubstructureVerdict v;
        try {
            d = inbox.screen(bytes, length, foreign ? other : table);
            if (d && d->problem == MessageProblem::None)
                v = judgeAtSubstructure(inbox, session, d->message, expected, answered, now);
        } catch (const std::exception& e) {
            fuzz::violated("the substructure's receiving logic threw", e.what());
        }
        const LinkCounts& after = inbox.counts();
        if (after.received != before.received + 1) fuzz::violated("a datagram not counted received", "");
        const bool taken = d && d->problem == MessageProblem::None &&
                           v.action != SubstructureVerdict::Action::Drop &&
                           v.action != SubstructureVerdict::Action::Bad;
        if (taken) ++accepted;
        if (after.received != sumOfCounts(after) + accepted)
            fuzz::violated("the counts do not add up to the datagrams received", std::to_string(n));
        if (!taken) {
            if (inbox.lastSeq() != seqBefore || inbox.lastGoodAt() != goodBefore)
                fuzz::violated("a dropped datagram changed the inbox's state", std::to_string(n));
            if (sumOfCounts(after) != sumOfCounts(before) + 1)
                fuzz::violated("a dropped datagram not counted exactly once", std::to_string(n));
            if (v.action == SubstructureVerdict::Action::Bad) {
                if (!v.bad) fuzz::violated("a bad measurement without its value", std::to_string(n));
                fuzz::checkMessage(v.bad->text);
                break;  // the run stops (link.bad_measurement)
            }
            if (d && d->problem != MessageProblem::None) fuzz::checkMessage(d->detail);
            continue;
        }
        const LinkMessage& m = d->message;
        if (foreign) fuzz::violated("another sender's message accepted", std::to_string(n));
        if (!seqBefore || !seqNewer(m.seq, *seqBefore) || inbox.lastSeq() != m.seq ||
            inbox.lastGoodAt() != now)
            fuzz::violated("an accepted message not newer, or not recorded", std::to_string(m.seq));
        if (v.action == SubstructureVerdict::Action::Bye) break;  // the run ends
        if (m.type != MessageType::Measurement || m.values.size() != session.measurements.size())
            fuzz::violated("something other than a measurement of the agreed channels accepted", "");
        for (double x : m.values)
            if (!std::isfinite(x)) fuzz::violated("an accepted measurement has a non-finite value", "");
        if (badMeasurementOf(session.measurements, m.values, long(m.sample), 1.0 / session.rateHz))
            fuzz::violated("an accepted measurement has a value out of range", "");
        if (v.action == SubstructureVerdict::Action::Resend) {
            if (m.sample != answered) fuzz::violated("a resend of another sample than the answered", "");
            continue;
        }
        if (m.sample < expected || (session.mode == LinkMode::Lockstep && m.sample != expected))
            fuzz::violated("a measurement of the wrong sample accepted", std::to_string(m.sample));
        // The driver answers it (SubstructureLink::sendTarget) and waits for the next.
        answered = long(m.sample);
        expected = answered + 1;
    }
    return 0;
}
