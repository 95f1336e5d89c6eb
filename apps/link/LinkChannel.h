#pragma once
// LinkChannel: the datagram transport both sides of a vrths link stand on
// (docs/LINK.md). It numbers what it sends (seq) and stamps it with
// CLOCK_MONOTONIC; of what comes in it keeps only well-formed messages of
// this protocol version, from the peer once one is set, with a seq above the
// last accepted one, and counts everything else (LinkCounts) without ever
// throwing on it.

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

class LinkChannel {
public:
    explicit LinkChannel(UdpSocket socket) : m_socket(std::move(socket)) {}

    /// The one address messages are accepted from and sent to from now on,
    /// seq the number of its message that made it the peer.
    void setPeer(const sockaddr_in& peer, uint32_t seq);
    const std::optional<sockaddr_in>& peer() const { return m_peer; }

    /// Sends a message of values (measurement, target) or text to `to` (default: the peer).
    void send(MessageType type, long sample, const std::vector<double>& values);
    void send(MessageType type, long sample, const std::string& text);
    void sendTo(const sockaddr_in& to, MessageType type, long sample, const std::string& text);

    /// The next datagram within `timeout` [s], checked by decodeMessage and
    /// counted when bad; none on a timeout. Without a peer any sender's is
    /// returned (the handshake); with one, another sender's is counted as
    /// foreign and a seq at or below the last accepted one as out of order,
    /// and both are skipped.
    std::optional<ReceivedDatagram> receive(double timeout);
    /// The next good message from the peer within `timeout` (bad ones counted and skipped).
    std::optional<LinkMessage> receiveGood(double timeout);

    /// CLOCK_MONOTONIC [s] when the last good message from the peer came (or when the peer was set).
    double lastGoodAt() const { return m_lastGoodAt; }
    void markGood(double at) { m_lastGoodAt = at; }

    LinkCounts& counts() { return m_counts; }
    const LinkCounts& counts() const { return m_counts; }

private:
    void sendMessage(const sockaddr_in& to, LinkMessage& m);

    UdpSocket m_socket;
    std::optional<sockaddr_in> m_peer;
    uint32_t m_seq = 0;
    std::optional<uint32_t> m_lastSeq;  // of the peer
    double m_lastGoodAt = 0;
    LinkCounts m_counts;
    std::vector<unsigned char> m_buffer = std::vector<unsigned char>(kLinkMaxMessageBytes);
};

}  // namespace vrths
