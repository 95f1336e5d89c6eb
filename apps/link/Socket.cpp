#include "Socket.h"

#include <arpa/inet.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "models/Config.h"
#include "models/Numbers.h"

namespace vrths {

namespace {

std::string systemError(const std::string& what) { return what + ": " + std::strerror(errno); }

int pollMilliseconds(double seconds) {
    if (!(seconds > 0)) return 0;
    return int(std::min(std::ceil(seconds * 1e3), 3.6e6));
}

/// Waits until fd is readable, at most `timeout` [s]; false on a timeout.
bool waitReadable(int fd, double timeout) {
    const auto until =
        std::chrono::steady_clock::now() + std::chrono::duration<double>(std::max(0.0, timeout));
    for (;;) {
        pollfd p{fd, POLLIN, 0};
        const double left = std::chrono::duration<double>(until - std::chrono::steady_clock::now()).count();
        const int r = ::poll(&p, 1, pollMilliseconds(left));
        if (r > 0) return true;
        if (r == 0) return false;
        if (errno != EINTR) throw std::runtime_error(systemError("poll"));
        if (left <= 0) return false;  // a signal at the very end
    }
}

void bindTo(int fd, Endpoint& endpoint) {
    const int on = 1;
    ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &on, sizeof on);
    if (::bind(fd, reinterpret_cast<const sockaddr*>(&endpoint.address), sizeof endpoint.address) != 0)
        throw std::runtime_error(systemError("cannot listen on " + endpoint.text()));
    sockaddr_in bound{};
    socklen_t len = sizeof bound;
    ::getsockname(fd, reinterpret_cast<sockaddr*>(&bound), &len);
    endpoint.port = ntohs(bound.sin_port);
    endpoint.address.sin_port = bound.sin_port;
}

}  // namespace

std::string Endpoint::text() const { return scheme + "://" + host + ":" + std::to_string(port); }

Endpoint parseEndpoint(const std::string& text, const std::string& key,
                       const std::vector<std::string>& schemes) {
    const auto bad = [&](const std::string& why) { return ConfigError(key, text, why); };
    std::string expected;
    for (const auto& s : schemes) expected += (expected.empty() ? "" : " or ") + s + "://HOST:PORT";
    const auto sep = text.find("://");
    if (sep == std::string::npos) throw bad("expected " + expected);
    Endpoint e;
    e.scheme = text.substr(0, sep);
    if (std::find(schemes.begin(), schemes.end(), e.scheme) == schemes.end())
        throw bad("expected " + expected);
    const std::string rest = text.substr(sep + 3);
    const auto colon = rest.rfind(':');
    if (colon == std::string::npos || colon == 0) throw bad("expected " + expected);
    e.host = rest.substr(0, colon);
    e.port = int(parseInteger(key, rest.substr(colon + 1), 0, 65535));
    e.address.sin_family = AF_INET;
    e.address.sin_port = htons(uint16_t(e.port));
    const std::string numeric = e.host == "localhost" ? "127.0.0.1" : e.host;
    if (::inet_pton(AF_INET, numeric.c_str(), &e.address.sin_addr) != 1)
        throw bad("the host must be an IPv4 address (a.b.c.d) or localhost");
    return e;
}

std::string addressText(const sockaddr_in& a) {
    char host[INET_ADDRSTRLEN] = "?";
    ::inet_ntop(AF_INET, &a.sin_addr, host, sizeof host);
    return std::string(host) + ":" + std::to_string(ntohs(a.sin_port));
}

bool sameAddress(const sockaddr_in& a, const sockaddr_in& b) {
    return a.sin_addr.s_addr == b.sin_addr.s_addr && a.sin_port == b.sin_port;
}

FileDescriptor::~FileDescriptor() {
    if (m_fd >= 0) ::close(m_fd);
}

FileDescriptor& FileDescriptor::operator=(FileDescriptor&& o) noexcept {
    if (this != &o) {
        if (m_fd >= 0) ::close(m_fd);
        m_fd = o.release();
    }
    return *this;
}

// --- UDP ----------------------------------------------------------------------

UdpSocket UdpSocket::bound(Endpoint& endpoint) {
    FileDescriptor fd(::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0));
    if (fd.get() < 0) throw std::runtime_error(systemError("socket"));
    bindTo(fd.get(), endpoint);
    return UdpSocket(std::move(fd));
}

UdpSocket UdpSocket::client() {
    FileDescriptor fd(::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0));
    if (fd.get() < 0) throw std::runtime_error(systemError("socket"));
    return UdpSocket(std::move(fd));
}

void UdpSocket::sendTo(const sockaddr_in& to, const void* data, size_t n) const {
    for (;;) {
        const ssize_t r = ::sendto(m_fd.get(), data, n, 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
        if (r == ssize_t(n)) return;
        // A refused port (the peer gone: ICMP unreachable) is not an error of
        // ours; the peer's silence is the watchdog's business.
        if (r < 0 && (errno == ECONNREFUSED || errno == EINTR)) {
            if (errno == ECONNREFUSED) return;
            continue;
        }
        throw std::runtime_error(systemError("send to " + addressText(to)));
    }
}

long UdpSocket::receive(void* buf, size_t cap, double timeout, sockaddr_in& from) const {
    for (;;) {
        if (!waitReadable(m_fd.get(), timeout)) return -1;
        socklen_t len = sizeof from;
        const ssize_t r =
            ::recvfrom(m_fd.get(), buf, cap, MSG_TRUNC, reinterpret_cast<sockaddr*>(&from), &len);
        if (r >= 0) return long(r);
        // ECONNREFUSED: an earlier datagram of ours was refused; nothing to read.
        if (errno == EINTR || errno == ECONNREFUSED || errno == EAGAIN) {
            timeout = 0;  // what was readable is gone: look once more without waiting
            continue;
        }
        throw std::runtime_error(systemError("receive"));
    }
}

// --- TCP ----------------------------------------------------------------------

TcpListener TcpListener::bound(Endpoint& endpoint) {
    FileDescriptor fd(::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0));
    if (fd.get() < 0) throw std::runtime_error(systemError("socket"));
    bindTo(fd.get(), endpoint);
    if (::listen(fd.get(), 1) != 0) throw std::runtime_error(systemError("listen on " + endpoint.text()));
    return TcpListener(std::move(fd));
}

std::optional<TcpStream> TcpListener::accept(double timeout) {
    if (!waitReadable(m_fd.get(), timeout)) return std::nullopt;
    sockaddr_in peer{};
    socklen_t len = sizeof peer;
    FileDescriptor fd(::accept4(m_fd.get(), reinterpret_cast<sockaddr*>(&peer), &len, SOCK_CLOEXEC));
    if (fd.get() < 0) {
        if (errno == EINTR || errno == ECONNABORTED) return std::nullopt;
        throw std::runtime_error(systemError("accept"));
    }
    const int on = 1;
    ::setsockopt(fd.get(), IPPROTO_TCP, TCP_NODELAY, &on, sizeof on);
    m_fd = FileDescriptor();  // one client per run: the port is free again
    TcpStream s(std::move(fd), peer);
    s.quickAck();
    return s;
}

bool TcpStream::readExact(void* buf, size_t n, double timeout) {
    auto* p = static_cast<unsigned char*>(buf);
    size_t got = 0;
    while (got < n) {
        if (!waitReadable(m_fd.get(), timeout)) {
            if (got == 0) return false;
            throw std::runtime_error("the client stopped sending within a message (" + std::to_string(got) +
                                     " of " + std::to_string(n) + " bytes)");
        }
        const ssize_t r = ::recv(m_fd.get(), p + got, n - got, 0);
        if (r == 0) {
            m_closed = true;
            throw std::runtime_error("the client closed the connection after " + std::to_string(got) +
                                     " of " + std::to_string(n) + " bytes");
        }
        if (r < 0) {
            if (errno == EINTR) continue;
            if (errno == ECONNRESET) m_closed = true;
            throw std::runtime_error(systemError("receive from " + addressText(m_peer)));
        }
        got += size_t(r);
        quickAck();
    }
    return true;
}

void TcpStream::writeAll(const void* data, size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    size_t sent = 0;
    while (sent < n) {
        const ssize_t r = ::send(m_fd.get(), p + sent, n - sent, MSG_NOSIGNAL);
        if (r < 0) {
            if (errno == EINTR) continue;
            if (errno == EPIPE || errno == ECONNRESET) m_closed = true;
            throw std::runtime_error(systemError("send to " + addressText(m_peer)));
        }
        sent += size_t(r);
    }
}

void TcpStream::quickAck() {
    const int on = 1;
    ::setsockopt(m_fd.get(), IPPROTO_TCP, TCP_QUICKACK, &on, sizeof on);
}

}  // namespace vrths
