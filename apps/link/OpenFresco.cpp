#include "OpenFresco.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <optional>
#include <stdexcept>

#include "LinkSession.h"
#include "LittleEndian.h"
#include "Pacer.h"
#include "SingleReference.h"
#include "controllers/loop/LoopStopRequest.h"
#include "models/InterfaceForce.h"
#include "models/Numbers.h"

namespace vrths {

namespace {

constexpr const char* kKinds[5] = {"disp", "vel", "accel", "force", "time"};
constexpr long kMaxDataSize = 65536;
/// The site variant's open and setup are this long whatever the data size (OF_Network_dataSize).
constexpr size_t kSiteHandshakeDoubles = 256;

std::string commandName(int code) {
    switch (code) {
        case kFrescoOpen:
            return "open";
        case kFrescoSetup:
            return "setup";
        case kFrescoSetTrialResponse:
            return "setTrialResponse";
        case kFrescoExecute:
            return "execute";
        case kFrescoCommitState:
            return "commitState";
        case kFrescoGetDaqResponse:
            return "getDaqResponse";
        case kFrescoGetDisp:
            return "getDisp";
        case kFrescoGetVel:
            return "getVel";
        case kFrescoGetAccel:
            return "getAccel";
        case kFrescoGetForce:
            return "getForce";
        case kFrescoGetTime:
            return "getTime";
        case kFrescoGetInitialStiff:
            return "getInitialStiff";
        case kFrescoGetTangentStiff:
            return "getTangentStiff";
        case kFrescoGetDamp:
            return "getDamp";
        case kFrescoGetMass:
            return "getMass";
        case kFrescoShutdown:
            return "shutdown";
        case kFrescoDie:
            return "DIE";
        default:
            return "unknown";
    }
}

std::string sizesText(const int (&s)[5]) {
    std::string t;
    for (int i = 0; i < 5; ++i) t += std::string(i ? ", " : "") + kKinds[i] + " " + std::to_string(s[i]);
    return t;
}

}  // namespace

FrescoSizes readElementHeader(const unsigned char* p) {
    FrescoSizes s;
    for (int i = 0; i < 5; ++i) s.ctrl[i] = le::getInt32(p + 4 * i);
    for (int i = 0; i < 5; ++i) s.daq[i] = le::getInt32(p + 20 + 4 * i);
    s.dataSize = le::getInt32(p + 40);
    return s;
}

std::string refusalOf(const FrescoSizes& s, size_t n) {
    const std::string sizes = " (trial: " + sizesText(s.ctrl) + "; answer: " + sizesText(s.daq) + ")";
    const int N = int(n);
    // One table's wording as ever; several tables' names their number.
    const std::string dof = n == 1 ? "one degree of freedom" : std::to_string(n) + " degrees of freedom";
    const std::string sizeText = n == 1 ? "0 or 1" : "0 or " + std::to_string(n);
    if (s.ctrl[0] != N)
        return n == 1 ? "the trial must carry exactly one displacement: vrths serves one "
                        "displacement-controlled "
                        "degree of freedom" +
                            sizes
                      : "the trial must carry " + std::to_string(n) +
                            " displacements, one per table: vrths serves the car's " + std::to_string(n) +
                            " tables as " + dof + sizes;
    if (s.ctrl[3] != 0) return "force control is not served: the table follows displacements" + sizes;
    for (int i : {1, 2})
        if (s.ctrl[i] != 0 && s.ctrl[i] != N)
            return std::string("the trial's ") + kKinds[i] + " size must be " + sizeText + " (" + dof + ")" +
                   sizes;
    if (s.ctrl[4] != 0 && s.ctrl[4] != 1)
        return std::string("the trial's time size must be 0 or 1 (") + dof + ")" + sizes;
    for (int i = 0; i < 5; ++i) {
        const int one = i == 4 ? 1 : N;
        if (s.daq[i] != 0 && s.daq[i] != one)
            return std::string("the answer's ") + kKinds[i] + " size must be " +
                   (i == 4 ? std::string("0 or 1") : sizeText) + " (" + dof + ")" + sizes;
    }
    long trial = 1, answer = 0;
    for (int i = 0; i < 5; ++i) {
        trial += s.ctrl[i];
        answer += s.daq[i];
    }
    const long matrix = long(n * n);
    if (s.dataSize < trial || s.dataSize < answer || s.dataSize < matrix || s.dataSize < 1 ||
        s.dataSize > kMaxDataSize)
        return "dataSize " + std::to_string(s.dataSize) + " must hold the command and the trial (" +
               std::to_string(trial) + ") and the answer (" + std::to_string(answer) + ")" +
               (n == 1 ? std::string()
                       : " and the " + std::to_string(n) + " x " + std::to_string(n) + " stiffness") +
               ", at most " + std::to_string(kMaxDataSize) + sizes;
    return "";
}

// --- the transport: one TCP client, or one UDP peer -----------------------------

struct OpenFrescoServer::Transport {
    enum class Read { Ok, Timeout, Closed };

    std::optional<TcpListener> listener;
    std::optional<TcpStream> stream;
    std::optional<UdpSocket> udp;
    std::optional<sockaddr_in> peer;
    std::deque<unsigned char> pending;  // UDP bytes received, not yet read
    size_t largest = 0;                 // the client's largest datagram [bytes]
    std::vector<unsigned char> datagram = std::vector<unsigned char>(65536);
    std::string closedHow;  // the last Read::Closed's words ("the client closed the connection after ...")

    /// Waits for the client at most `timeout` [s].
    bool waitClient(double timeout) {
        if (listener) {
            stream = listener->accept(timeout);
            return stream.has_value();
        }
        sockaddr_in from{};
        const long n = udp->receive(datagram.data(), datagram.size(), timeout, from);
        if (n < 0) return false;
        peer = from;
        if (n == 1) {  // OpenSees's UDP handshake: 'a', answered 'b'
            const unsigned char b = 'b';
            udp->sendTo(*peer, &b, 1);
        } else {
            pending.insert(pending.end(), datagram.begin(),
                           datagram.begin() + std::min<long>(n, long(datagram.size())));
            largest = size_t(n);
        }
        return true;
    }

    Read read(void* buf, size_t n, double timeout) {
        if (stream) {
            try {
                return stream->readExact(buf, n, timeout) ? Read::Ok : Read::Timeout;
            } catch (const std::runtime_error& e) {
                if (!stream->closed()) throw;
                closedHow = e.what();
                return Read::Closed;
            }
        }
        const double until = monotonicSeconds() + timeout;
        while (pending.size() < n) {
            sockaddr_in from{};
            const long got = udp->receive(datagram.data(), datagram.size(), until - monotonicSeconds(), from);
            if (got < 0) return Read::Timeout;
            if (!sameAddress(from, *peer)) continue;  // one client
            pending.insert(pending.end(), datagram.begin(),
                           datagram.begin() + std::min<long>(got, long(datagram.size())));
            largest = std::max(largest, size_t(got));
        }
        auto* out = static_cast<unsigned char*>(buf);
        std::copy(pending.begin(), pending.begin() + long(n), out);
        pending.erase(pending.begin(), pending.begin() + long(n));
        return Read::Ok;
    }

    /// false when the client is gone.
    bool write(const unsigned char* data, size_t n) {
        if (stream) {
            try {
                stream->writeAll(data, n);
                return true;
            } catch (const std::runtime_error&) {
                if (stream->closed()) return false;
                throw;
            }
        }
        const size_t piece = largest > 0 ? largest : n;
        for (size_t sent = 0; sent < n; sent += piece)
            udp->sendTo(*peer, data + sent, std::min(piece, n - sent));
        return true;
    }
};

OpenFrescoServer::OpenFrescoServer(Endpoint listen, const OpenFrescoParams& params, const LinkParams& link,
                                   Specimen specimen, double Ts)
    : m_endpoint(std::move(listen)),
      m_params(params),
      m_link(link),
      m_specimen(std::move(specimen)),
      m_Ts(Ts),
      m_transport(std::make_unique<Transport>()),
      m_n(m_specimen.tables()),
      m_target(m_n, 0.0),
      m_previousX(m_n, 0.0),
      m_force(m_n, 0.0),
      m_response(4 * m_n + 1, 0.0) {
    if (m_endpoint.scheme == "tcp")
        m_transport->listener.emplace(TcpListener::bound(m_endpoint));
    else
        m_transport->udp.emplace(UdpSocket::bound(m_endpoint));
}

OpenFrescoServer::~OpenFrescoServer() = default;

bool OpenFrescoServer::accept(const std::function<bool()>& stopWaiting) {
    while (!m_transport->waitClient(0.2))
        if (stopWaiting && stopWaiting()) return false;
    Transport& tr = *m_transport;
    const auto need = [&](void* buf, size_t n, const char* what) {
        const Transport::Read r = tr.read(buf, n, m_link.timeout);
        if (r == Transport::Read::Closed)
            throw std::runtime_error("openfresco: " + tr.closedHow + " of its " + what);
        if (r != Transport::Read::Ok)
            throw std::runtime_error(std::string("openfresco: the client sent no ") + what +
                                     " within link.timeout = " + formatExact(m_link.timeout) + " s");
    };
    const auto doubles = [&](size_t n, const char* what) {
        m_bytes.resize(8 * n);
        need(m_bytes.data(), m_bytes.size(), what);
        std::vector<double> v(n);
        for (size_t i = 0; i < n; ++i) v[i] = le::getDouble(m_bytes.data() + 8 * i);
        return v;
    };
    const auto ints = [&](int(&out)[5], const char* what) {
        unsigned char b[20];
        need(b, sizeof b, what);
        for (int i = 0; i < 5; ++i) out[i] = le::getInt32(b + 4 * i);
    };
    if (m_params.variant == OpenFrescoVariant::Element) {
        unsigned char header[44];
        need(header, sizeof header, "header (11 integers)");
        m_sizes = readElementHeader(header);
    } else {
        if (tr.stream) {
            // The endianness word: the client's int 1 in its order, answered with ours (little-endian).
            unsigned char word[4];
            need(word, sizeof word, "endianness word");
            const unsigned char one[4] = {1, 0, 0, 0};
            tr.write(one, sizeof one);
        }
        const std::vector<double> open = doubles(kSiteHandshakeDoubles, "open");
        if (int(open[0]) != kFrescoOpen)
            throw std::runtime_error("openfresco: the site's first message is command " +
                                     std::to_string(int(open[0])) + ", expected open (1)");
        // [completed, our tag, the client's own version]: every OpenFresco version passes its equality check.
        m_reply.assign(kSiteHandshakeDoubles, 0.0);
        m_reply[1] = double(m_params.tag);
        m_reply[2] = open[2];
        reply();
        const std::vector<double> setup = doubles(kSiteHandshakeDoubles, "setup");
        if (int(setup[0]) != kFrescoSetup)
            throw std::runtime_error("openfresco: the site's second message is command " +
                                     std::to_string(int(setup[0])) + ", expected setup (2)");
        m_sizes.dataSize = long(setup[1]);
        ints(m_sizes.ctrl, "trial sizes");
        ints(m_sizes.daq, "output sizes");
    }
    const std::string refusal = refusalOf(m_sizes, m_n);
    if (!refusal.empty()) throw std::runtime_error("openfresco: the client's sizes are refused: " + refusal);
    m_request.assign(size_t(m_sizes.dataSize), 0.0);
    m_reply.assign(size_t(m_sizes.dataSize), 0.0);
    return true;
}

void OpenFrescoServer::reply() {
    m_bytes.clear();
    for (double v : m_reply) le::putDouble(m_bytes, v);
    m_transport->write(m_bytes.data(), m_bytes.size());
}

std::vector<std::string> OpenFrescoServer::signalNames() const {
    if (m_specimen.platenMasses.empty()) return {"F_interface"};
    std::vector<std::string> names;
    for (size_t i = 0; i < m_n; ++i) names.push_back("F_interface_" + std::to_string(i + 1));
    return names;
}

void OpenFrescoServer::signalValues(double* out, size_t n) const {
    for (size_t i = 0; i < n && i < m_n; ++i) out[i] = m_force[i];
}

void OpenFrescoServer::stopped(long k, double t, const std::string& reason, const std::string& why,
                               double* xr) {
    m_ramp.trip(k, t, m_target, m_link.rampTime, m_Ts, reason, why);
    m_ramp.step(k, t, xr);
}

void OpenFrescoServer::respond(const Measurement* y) {
    for (size_t j = 0; j < m_n; ++j) {
        // Table j's interface force, as the bridge substructure takes it.
        const double mt =
            m_specimen.platenMasses.empty() ? m_specimen.platenMass : m_specimen.platenMasses[j];
        m_force[j] = interfaceForce(y[j], mt);
        m_response[j] = y[j].x_table;
        m_response[m_n + j] = (y[j].x_table - m_previousX[j]) / m_Ts;
        m_response[2 * m_n + j] = y[j].a_table;
        m_response[3 * m_n + j] = m_force[j];
        m_previousX[j] = y[j].x_table;
    }
    m_response[4 * m_n] = y[0].t;
}

bool OpenFrescoServer::answerRequest(int code) {
    // Block kind i of the answer: n values (time: one) from m_response.
    const auto block = [&](int i, size_t& at) {
        const size_t size = size_t(m_sizes.daq[i]);
        for (size_t j = 0; j < size; ++j) m_reply[at++] = m_response[size_t(i) * m_n + j];
    };
    if (code == kFrescoGetDaqResponse) {
        size_t at = 0;
        for (int i = 0; i < 5; ++i) block(i, at);
    } else if (code >= kFrescoGetDisp && code <= kFrescoGetTime) {
        // One block, at its place in the getDaqResponse answer.
        const int kind = code - kFrescoGetDisp;
        size_t at = 0;
        for (int i = 0; i < kind; ++i) at += size_t(m_sizes.daq[i]);
        block(kind, at);
    } else if (code <= kFrescoGetTangentStiff) {
        // The n x n diagonal of the tables' oil-column stiffnesses (1 x 1
        // for one table); no damping or mass of its own (they are in the
        // measured force): 0.
        for (size_t j = 0; j < m_n; ++j)
            m_reply[j * m_n + j] =
                m_specimen.stiffnesses.empty() ? m_specimen.tangentStiffness : m_specimen.stiffnesses[j];
    }
    try {
        reply();
        return true;
    } catch (const std::runtime_error&) {
        return false;
    }
}

double OpenFrescoServer::reference(long k, double t, const Measurement& y) {
    return singleReference(*this, m_n, "OpenFrescoServer", k, t, y);
}

void OpenFrescoServer::references(long k, double t, const Measurement* y, double* xr) {
    if (m_ramp.active()) return m_ramp.step(k, t, xr);
    // The answers of this sample: the response to the last trial, one sample on.
    respond(y);
    const bool site = m_params.variant == OpenFrescoVariant::Site;
    const size_t n = m_request.size();
    m_bytes.resize(8 * n);
    for (;;) {
        const Transport::Read r = m_transport->read(m_bytes.data(), m_bytes.size(), m_link.timeout);
        if (r == Transport::Read::Timeout)
            return stopped(k, t, "link.timeout",
                           "no request from the OpenFresco client for " + formatExact(m_link.timeout) + " s",
                           xr);
        if (r == Transport::Read::Closed)
            return stopped(k, t, "link.peer_stopped",
                           "the OpenFresco client closed the connection without DIE (99)", xr);
        for (size_t i = 0; i < n; ++i) m_request[i] = le::getDouble(m_bytes.data() + 8 * i);
        const int code = int(m_request[0]);
        ++m_commands[code];
        std::fill(m_reply.begin(), m_reply.end(), 0.0);
        if (code == kFrescoSetTrialResponse) {
            // The trial's displacement block (n values) starts at 1. A
            // number no table can follow is refused as the link refuses a
            // measurement (docs/LINK.md "Bad numbers"): the last good target
            // ramps to rest.
            for (size_t j = 0; j < m_n; ++j) {
                const double trial = m_request[1 + j];
                if (!(std::fabs(trial) <= kLinkMaxDisplacement))
                    return stopped(k, t, "link.bad_measurement",
                                   "the OpenFresco client's trial displacement " +
                                       (m_n == 1 ? std::string() : std::to_string(j + 1) + " ") +
                                       formatExact(trial) + " at sample " + std::to_string(k) +
                                       (std::isfinite(trial) ? ", beyond the link's bound " +
                                                                   formatExact(kLinkMaxDisplacement) + " m"
                                                             : ", not a finite number"),
                                   xr);
            }
            std::copy(m_request.begin() + 1, m_request.begin() + 1 + long(m_n), m_target.begin());
            std::copy(m_target.begin(), m_target.end(), xr);
            return;
        }
        if (code == kFrescoDie) {
            if (site) {
                m_reply[0] = 4;  // received
                m_reply[1] = double(m_params.tag);
                try {
                    reply();
                } catch (const std::runtime_error&) {
                }
            }
            LoopStop s;
            s.status = RunStatus::Ok;
            s.reason = "openfresco.die";
            s.sample = k;
            s.time = t;
            s.message = "the OpenFresco client ended the trial (DIE) at sample " + std::to_string(k);
            throw LoopStopRequest(s, m_target[0]);
        }
        if (code == kFrescoCommitState || (!site && (code == kFrescoOpen || code == kFrescoSetup))) continue;
        const bool data =
            code == kFrescoGetDaqResponse || (!site && code >= kFrescoGetDisp && code <= kFrescoGetMass);
        if (!data)
            return stopped(k, t, "openfresco.unsupported",
                           "command " + std::to_string(code) + " (" + commandName(code) +
                               ") is not served by the " + (site ? "site" : "element") +
                               " variant (docs/LINK.md lists those that are)",
                           xr);
        if (code >= kFrescoGetDisp && code <= kFrescoGetTime && m_sizes.daq[code - kFrescoGetDisp] == 0)
            return stopped(k, t, "openfresco.unsupported",
                           "the client asked for its " + std::string(kKinds[code - kFrescoGetDisp]) + " (" +
                               commandName(code) + ") but declared none in its answer sizes",
                           xr);
        if (!answerRequest(code))
            return stopped(k, t, "link.peer_stopped", "the OpenFresco client closed the connection", xr);
    }
}

JsonObject OpenFrescoServer::metrics() const {
    JsonObject o;
    o.set("variant", nameOf(kOpenFrescoVariants, m_params.variant)).set("endpoint", m_endpoint.text());
    if (m_transport->stream) o.set("client", addressText(m_transport->stream->peer()));
    if (m_transport->peer) o.set("client", addressText(*m_transport->peer));
    o.set("data_size", m_sizes.dataSize);
    o.set("trial_sizes", sizesText(m_sizes.ctrl)).set("answer_sizes", sizesText(m_sizes.daq));
    if (m_specimen.stiffnesses.empty())
        o.set("tangent_stiffness_n_m", m_specimen.tangentStiffness);
    else
        o.set("tangent_stiffness_n_m", m_specimen.stiffnesses);  // the diagonal, table by table
    o.set("degrees_of_freedom", long(m_n));
    JsonObject commands;
    for (const auto& [code, count] : m_commands)
        commands.set(std::to_string(code) + " " + commandName(code), count);
    o.set("commands", commands);
    if (m_ramp.active()) o.set("watchdog", m_ramp.record());
    return o;
}

}  // namespace vrths
