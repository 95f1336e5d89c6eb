#pragma once
// The network endpoints of the link and of the OpenFresco server: an
// address written udp://HOST:PORT or tcp://HOST:PORT (IPv4; HOST numeric or
// "localhost"; PORT 0 when listening: the system picks a free one), and thin
// POSIX socket wrappers whose every wait is bounded (poll with a timeout) and
// whose every failure throws std::runtime_error naming the endpoint and the
// system's reason. No threads: the caller's loop owns the timing.

#include <netinet/in.h>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace vrths {

struct Endpoint {
    std::string scheme;  ///< "udp" or "tcp"
    std::string host;    ///< as given
    int port = 0;
    sockaddr_in address{};  ///< the IPv4 address it names
    /// scheme://host:port (with the port actually bound when it was 0).
    std::string text() const;
};

/// Parses `text` (the value of option `key`); a scheme not in `schemes`, a
/// host that is no IPv4 address (nor localhost) or a port outside 0..65535
/// is a ConfigError naming key and value.
Endpoint parseEndpoint(const std::string& text, const std::string& key,
                       const std::vector<std::string>& schemes);

/// a.b.c.d:port of an IPv4 socket address.
std::string addressText(const sockaddr_in& a);
bool sameAddress(const sockaddr_in& a, const sockaddr_in& b);

/// A socket descriptor, closed when destroyed (movable).
class FileDescriptor {
public:
    FileDescriptor() = default;
    explicit FileDescriptor(int fd) : m_fd(fd) {}
    ~FileDescriptor();
    FileDescriptor(FileDescriptor&& o) noexcept : m_fd(o.release()) {}
    FileDescriptor& operator=(FileDescriptor&& o) noexcept;
    FileDescriptor(const FileDescriptor&) = delete;
    FileDescriptor& operator=(const FileDescriptor&) = delete;
    int get() const { return m_fd; }
    int release() {
        const int fd = m_fd;
        m_fd = -1;
        return fd;
    }

private:
    int m_fd = -1;
};

/// A UDP socket.
class UdpSocket {
public:
    /// Bound to the endpoint's address (port 0: a free one); `endpoint.text()` then names the bound port.
    static UdpSocket bound(Endpoint& endpoint);
    /// On an ephemeral port of any address, for sending to a server.
    static UdpSocket client();

    /// Sends one datagram (a full send or std::runtime_error).
    void sendTo(const sockaddr_in& to, const void* data, size_t n) const;
    /// Waits at most `timeout` [s] for one datagram; its bytes (up to cap)
    /// into buf and its sender into from. Returns the datagram's whole
    /// length (larger than cap when it was cut: MSG_TRUNC), or -1 when none
    /// came in time.
    long receive(void* buf, size_t cap, double timeout, sockaddr_in& from) const;

private:
    explicit UdpSocket(FileDescriptor fd) : m_fd(std::move(fd)) {}
    FileDescriptor m_fd;
};

/// One accepted TCP connection (the OpenFresco client).
class TcpStream {
public:
    /// Reads exactly n bytes, waiting at most `timeout` [s] for each part.
    /// false on a timeout before the first byte; std::runtime_error on a
    /// timeout within the message, on the peer's close (EOF: "the client
    /// closed the connection after N of n bytes") or an error.
    bool readExact(void* buf, size_t n, double timeout);
    /// Writes all n bytes (std::runtime_error on an error).
    void writeAll(const void* data, size_t n);
    /// TCP_QUICKACK again (Linux clears it after each receive): a peer that
    /// keeps Nagle on then does not wait ~40 ms for the ACK of a message we
    /// do not answer (docs/LINK.md).
    void quickAck();
    const sockaddr_in& peer() const { return m_peer; }
    /// True when the peer closed the connection (after readExact threw for it).
    bool closed() const { return m_closed; }

private:
    friend class TcpListener;
    TcpStream(FileDescriptor fd, sockaddr_in peer) : m_fd(std::move(fd)), m_peer(peer) {}
    FileDescriptor m_fd;
    sockaddr_in m_peer{};
    bool m_closed = false;
};

/// A TCP listening socket that accepts one connection and then closes.
class TcpListener {
public:
    /// Bound and listening (port 0: a free one; endpoint.text() then names it).
    static TcpListener bound(Endpoint& endpoint);
    /// Waits at most `timeout` [s] for a client; none when none came. The
    /// connection gets TCP_NODELAY; the listener closes (one client per run).
    std::optional<TcpStream> accept(double timeout);

private:
    explicit TcpListener(FileDescriptor fd) : m_fd(std::move(fd)) {}
    FileDescriptor m_fd;
};

}  // namespace vrths
