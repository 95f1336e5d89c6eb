#include "Pacer.h"

#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <time.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace vrths {

const char* const kPacerColumns[3] = {"wake_lateness", "compute_time", "slack"};

int64_t monotonicNanoseconds() {
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return int64_t(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

double monotonicSeconds() { return double(monotonicNanoseconds()) * 1e-9; }

namespace {

std::string policyName(int policy, int priority) {
    switch (policy) {
        case SCHED_FIFO:
            return "SCHED_FIFO " + std::to_string(priority);
        case SCHED_RR:
            return "SCHED_RR " + std::to_string(priority);
        case SCHED_OTHER:
            return "SCHED_OTHER";
        default:
            return "policy " + std::to_string(policy);
    }
}

/// A resource limit as text ("unlimited" or the number, scaled by `unit`).
std::string limitText(int resource, double unit, const char* suffix) {
    rlimit r{};
    if (getrlimit(resource, &r) != 0) return "unknown";
    if (r.rlim_cur == RLIM_INFINITY) return "unlimited";
    char text[40];
    std::snprintf(text, sizeof text, "%g%s", double(r.rlim_cur) / unit, suffix);
    return text;
}

}  // namespace

WallClockPacer::WallClockPacer(double Ts, const RealtimeParams& params) : m_Ts(Ts), m_params(params) {
    m_previousPolicy = sched_getscheduler(0);
    sched_param previous{};
    sched_getparam(0, &previous);
    m_previousPriority = previous.sched_priority;
    m_outcome.requested = params.priority;
    if (params.priority > 0) {
        sched_param p{};
        p.sched_priority = int(params.priority);
        if (sched_setscheduler(0, SCHED_FIFO, &p) == 0) {
            m_outcome.fifo = true;
        } else {
            const int err = errno;
            m_outcome.refusals.push_back(
                "SCHED_FIFO " + std::to_string(params.priority) + " refused: " + std::strerror(err) +
                " (it needs CAP_SYS_NICE or RLIMIT_RTPRIO >= " + std::to_string(params.priority) +
                "; RLIMIT_RTPRIO is " + limitText(RLIMIT_RTPRIO, 1, "") + ")");
        }
        if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
            m_outcome.memoryLocked = true;
        } else {
            const int err = errno;
            m_outcome.refusals.push_back(std::string("mlockall refused: ") + std::strerror(err) +
                                         " (it needs CAP_IPC_LOCK or an RLIMIT_MEMLOCK above the process's "
                                         "size; RLIMIT_MEMLOCK is " +
                                         limitText(RLIMIT_MEMLOCK, 1024.0 * 1024.0, " MiB") + ")");
        }
    }
    sched_param now{};
    sched_getparam(0, &now);
    m_outcome.policy = policyName(sched_getscheduler(0), now.sched_priority);
}

WallClockPacer::~WallClockPacer() {
    if (m_outcome.fifo) {
        sched_param p{};
        p.sched_priority = m_previousPriority;
        sched_setscheduler(0, m_previousPolicy, &p);
    }
    if (m_outcome.memoryLocked) munlockall();
}

int64_t WallClockPacer::scheduledAt(long k) const { return m_t0 + std::llround(double(k) * m_Ts * 1e9); }

void WallClockPacer::awaitSample(long k) {
    const int64_t entered = monotonicNanoseconds();
    if (m_awaited == 0) m_t0 = entered;
    const int64_t due = scheduledAt(k);
    if (entered < due) {
        timespec ts{};
        ts.tv_sec = time_t(due / 1000000000);
        ts.tv_nsec = long(due % 1000000000);
        // EINTR (a signal): sleep on to the same instant; the loop sees a stop request itself.
        while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
        }
    }
    const int64_t wake = monotonicNanoseconds();
    if (m_awaited == 0) {
        m_w = m_c = m_d = 0;
    } else {
        m_w = double(wake - due) * 1e-9;
        m_c = double(entered - m_lastWake) * 1e-9;
        m_d = double(due - entered) * 1e-9;
        m_lateness.add(m_w);
        m_compute.add(m_c);
        m_slack.add(m_d);
        if (m_d < 0) ++m_overruns;
        if (m_w >= m_Ts) ++m_missed;
    }
    m_lastWake = wake;
    ++m_awaited;
}

std::vector<std::string> WallClockPacer::columnNames() const {
    return {kPacerColumns[0], kPacerColumns[1], kPacerColumns[2]};
}

void WallClockPacer::columnValues(double* out, size_t n) const {
    const double values[3] = {m_w, m_c, m_d};
    for (size_t i = 0; i < n && i < 3; ++i) out[i] = values[i];
}

std::optional<LoopStop> WallClockPacer::check(long k, double t) {
    if (m_params.overrun != OverrunPolicy::Stop || !(m_d < 0)) return std::nullopt;
    LoopStop s;
    s.status = RunStatus::Interlock;
    s.reason = "realtime.overrun";
    s.quantity = "slack";
    s.sample = k;
    s.time = t;
    s.value = m_d;
    s.threshold = 0;
    char text[200];
    std::snprintf(text, sizeof text,
                  "realtime.overrun: the work before sample %ld ended %.1f us past its deadline (compute "
                  "%.1f us, period %.1f us) at t = %.4f s",
                  k, -m_d * 1e6, m_c * 1e6, m_Ts * 1e6, t);
    s.message = text;
    return s;
}

JsonObject WallClockPacer::metrics() const {
    JsonObject m;
    m.set("clock", "CLOCK_MONOTONIC, absolute sleeps (clock_nanosleep TIMER_ABSTIME)");
    m.set("sample_period_s", m_Ts).set("paced_samples", m_awaited);
    m.set("overrun_policy", nameOf(kOverrunPolicies, m_params.overrun));
    m.set("overruns", m_overruns).set("missed_samples", m_missed);
    m.set("wake_lateness_s", m_lateness.summary());
    m.set("compute_time_s", m_compute.summary());
    m.set("slack_s", m_slack.summary());
    m.set("priority_requested", m_outcome.requested).set("scheduler", m_outcome.policy);
    m.set("memory_locked", m_outcome.memoryLocked);
    if (!m_outcome.refusals.empty()) {
        std::string text;
        for (const auto& r : m_outcome.refusals) text += (text.empty() ? "" : "; ") + r;
        m.set("refused", text);
    }
    return m;
}

}  // namespace vrths
