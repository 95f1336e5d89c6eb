#include "LinkChannel.h"

#include <stdexcept>

#include "Pacer.h"

namespace vrths {

void LinkInbox::setPeer(const sockaddr_in& peer, uint32_t seq, double now) {
    m_peer = peer;
    m_lastSeq = seq;
    m_lastGoodAt = now;
}

std::optional<ReceivedDatagram> LinkInbox::screen(const unsigned char* data, size_t length,
                                                  const sockaddr_in& from) {
    ++m_counts.received;
    if (m_peer && !sameAddress(from, *m_peer)) {
        ++m_counts.foreign;
        return std::nullopt;
    }
    ReceivedDatagram d;
    d.from = from;
    DecodedMessage decoded = decodeMessage(data, length);
    d.problem = decoded.problem;
    d.detail = std::move(decoded.detail);
    d.message = std::move(decoded.message);
    if (d.problem != MessageProblem::None) {
        m_counts.count(d.problem);
        return d;
    }
    if (m_peer && m_lastSeq && !seqNewer(d.message.seq, *m_lastSeq)) {
        ++m_counts.outOfOrder;
        return std::nullopt;
    }
    return d;
}

void LinkInbox::accept(const LinkMessage& m, double now) {
    m_lastSeq = m.seq;
    m_lastGoodAt = now;
}

void LinkChannel::setPeer(const sockaddr_in& peer, uint32_t seq) {
    m_inbox.setPeer(peer, seq, monotonicSeconds());
}

void LinkChannel::accept(const LinkMessage& m) { m_inbox.accept(m, monotonicSeconds()); }

void LinkChannel::sendMessage(const sockaddr_in& to, LinkMessage& m) {
    m.seq = m_seq++;
    m.timestamp = monotonicSeconds();
    const std::vector<unsigned char> bytes = encodeMessage(m);
    m_socket.sendTo(to, bytes.data(), bytes.size());
    ++counts().sent;
}

void LinkChannel::send(MessageType type, long sample, const std::vector<double>& values) {
    if (!peer()) throw std::logic_error("LinkChannel: no peer to send to");
    LinkMessage m;
    m.type = type;
    m.sample = sample;
    m.values = values;
    sendMessage(*peer(), m);
}

void LinkChannel::send(MessageType type, long sample, const std::string& text) {
    if (!peer()) throw std::logic_error("LinkChannel: no peer to send to");
    sendTo(*peer(), type, sample, text);
}

void LinkChannel::sendTo(const sockaddr_in& to, MessageType type, long sample, const std::string& text) {
    LinkMessage m;
    m.type = type;
    m.sample = sample;
    m.text = text;
    sendMessage(to, m);
}

std::optional<ReceivedDatagram> LinkChannel::receive(double timeout) {
    const double until = monotonicSeconds() + timeout;
    for (;;) {
        sockaddr_in from{};
        const long n = m_socket.receive(m_buffer.data(), m_buffer.size(), until - monotonicSeconds(), from);
        if (n < 0) return std::nullopt;
        std::optional<ReceivedDatagram> d = m_inbox.screen(m_buffer.data(), size_t(n), from);
        if (d) return d;
    }
}

std::optional<LinkMessage> LinkChannel::receiveGood(double timeout) {
    const double until = monotonicSeconds() + timeout;
    for (;;) {
        std::optional<ReceivedDatagram> d = receive(until - monotonicSeconds());
        if (!d) return std::nullopt;
        if (d->problem == MessageProblem::None) return std::move(d->message);
    }
}

}  // namespace vrths
