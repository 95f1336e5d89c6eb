#include "LinkChannel.h"

#include <stdexcept>

#include "Pacer.h"

namespace vrths {

void LinkChannel::setPeer(const sockaddr_in& peer, uint32_t seq) {
    m_peer = peer;
    m_lastSeq = seq;
    m_lastGoodAt = monotonicSeconds();
}

void LinkChannel::sendMessage(const sockaddr_in& to, LinkMessage& m) {
    m.seq = m_seq++;
    m.timestamp = monotonicSeconds();
    const std::vector<unsigned char> bytes = encodeMessage(m);
    m_socket.sendTo(to, bytes.data(), bytes.size());
    ++m_counts.sent;
}

void LinkChannel::send(MessageType type, long sample, const std::vector<double>& values) {
    if (!m_peer) throw std::logic_error("LinkChannel: no peer to send to");
    LinkMessage m;
    m.type = type;
    m.sample = sample;
    m.values = values;
    sendMessage(*m_peer, m);
}

void LinkChannel::send(MessageType type, long sample, const std::string& text) {
    if (!m_peer) throw std::logic_error("LinkChannel: no peer to send to");
    sendTo(*m_peer, type, sample, text);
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
        ReceivedDatagram d;
        const long n = m_socket.receive(m_buffer.data(), m_buffer.size(), until - monotonicSeconds(), d.from);
        if (n < 0) return std::nullopt;
        ++m_counts.received;
        if (m_peer && !sameAddress(d.from, *m_peer)) {
            ++m_counts.foreign;
            continue;
        }
        DecodedMessage decoded = decodeMessage(m_buffer.data(), size_t(n));
        d.problem = decoded.problem;
        d.detail = decoded.detail;
        d.message = std::move(decoded.message);
        if (d.problem != MessageProblem::None) {
            m_counts.count(d.problem);
            return d;
        }
        if (m_peer) {
            if (m_lastSeq && d.message.seq <= *m_lastSeq) {
                ++m_counts.outOfOrder;
                continue;
            }
            m_lastSeq = d.message.seq;
            m_lastGoodAt = monotonicSeconds();
        }
        return d;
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
