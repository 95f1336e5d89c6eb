#pragma once
// LinkChannel: the datagram transport both sides of a vrths link stand on
// (docs/LINK.md). It numbers what it sends (seq) and stamps it with
// CLOCK_MONOTONIC; of what comes in it keeps only well-formed messages of
// this protocol version, from the peer once one is set, with a seq newer
// than the last accepted one (serial-number arithmetic: seqNewer), and
// counts everything else (LinkCounts) without ever throwing on it. Its
// receiving half is LinkInbox, which needs no socket: a message changes the
// inbox's state (the peer's last seq, the watchdog's clock) only when the
// end that reads it accepts it.

#include <optional>
#include <string>
#include <vector>

#include "LinkProtocol.h"
#include "LinkSession.h"
#include "Socket.h"

namespace vrths {

/// One datagram as received: its problem (None for a good message), who sent it.
struct ReceivedDatagram {
    MessageProblem problem = MessageProblem::None;
    std::string detail;
    sockaddr_in from{};
    LinkMessage message;
};

/// Serial-number arithmetic on the uint32 seq (RFC 1982): a is newer than b
/// when it is ahead by less than half the number space, 0 < (a - b) mod 2^32
/// < 2^31. The counter may wrap (0xFFFFFFFF, then 0); a number 2^31 or more
/// ahead reads as behind (a forged 0xFFFFFFFF is behind a young counter).
constexpr bool seqNewer(uint32_t a, uint32_t b) {
    const uint32_t ahead = a - b;
    return ahead != 0 && ahead < 0x80000000u;
}

/// The receiving half of a link's end, without its socket: what it knows of
/// its peer (the address, the seq of the last message it accepted, when
/// that came) and the counts. One datagram at a time, in two steps:
/// screen() decodes it and checks its sender and seq, changing nothing but
/// the counts; the end then looks at the message and accepts it (accept():
/// its seq becomes the last accepted, the watchdog's clock restarts) or
/// drops it, counting why, and then nothing else changes. So a message the
/// end drops (a stale target, whatever its seq) moves no state on.
class LinkInbox {
public:
    /// The peer from now on; seq: the number of its message that made it the peer; now [s].
    void setPeer(const sockaddr_in& peer, uint32_t seq, double now);
    const std::optional<sockaddr_in>& peer() const { return m_peer; }

    /// One datagram of `length` bytes (data holds min(length, kLinkMaxMessageBytes)) from `from`:
    /// counted as received; nullopt when it is skipped (another sender's once
    /// there is a peer: foreign; a seq not newer than the last accepted:
    /// out_of_order); else the datagram, its problem (counted) or None.
    /// Without a peer any sender's is returned (the handshake). Never throws.
    std::optional<ReceivedDatagram> screen(const unsigned char* data, size_t length, const sockaddr_in& from);
    /// The end took the peer's message m (screened, problem None) at `now` [s].
    void accept(const LinkMessage& m, double now);

    const std::optional<uint32_t>& lastSeq() const { return m_lastSeq; }
    double lastGoodAt() const { return m_lastGoodAt; }
    LinkCounts& counts() { return m_counts; }
    const LinkCounts& counts() const { return m_counts; }

private:
    std::optional<sockaddr_in> m_peer;
    std::optional<uint32_t> m_lastSeq;  // of the peer's last accepted message
    double m_lastGoodAt = 0;
    LinkCounts m_counts;
};

class LinkChannel {
public:
    explicit LinkChannel(UdpSocket socket) : m_socket(std::move(socket)) {}

    /// The one address messages are accepted from and sent to from now on,
    /// seq the number of its message that made it the peer.
    void setPeer(const sockaddr_in& peer, uint32_t seq);
    const std::optional<sockaddr_in>& peer() const { return m_inbox.peer(); }

    /// Sends a message of values (measurement, target) or text to `to` (default: the peer).
    void send(MessageType type, long sample, const std::vector<double>& values);
    void send(MessageType type, long sample, const std::string& text);
    void sendTo(const sockaddr_in& to, MessageType type, long sample, const std::string& text);

    /// The next datagram within `timeout` [s] that LinkInbox::screen does
    /// not skip; none on a timeout.
    std::optional<ReceivedDatagram> receive(double timeout);
    /// The next good message from the peer within `timeout` (bad ones counted and skipped).
    std::optional<LinkMessage> receiveGood(double timeout);
    /// The end took the peer's message m (LinkInbox::accept, now).
    void accept(const LinkMessage& m);

    /// CLOCK_MONOTONIC [s] when the last accepted message from the peer came (or when the peer was set).
    double lastGoodAt() const { return m_inbox.lastGoodAt(); }

    LinkCounts& counts() { return m_inbox.counts(); }
    const LinkCounts& counts() const { return m_inbox.counts(); }
    LinkInbox& inbox() { return m_inbox; }

private:
    void sendMessage(const sockaddr_in& to, LinkMessage& m);

    UdpSocket m_socket;
    LinkInbox m_inbox;
    uint32_t m_seq = 0;
    std::vector<unsigned char> m_buffer = std::vector<unsigned char>(kLinkMaxMessageBytes);
};

}  // namespace vrths
