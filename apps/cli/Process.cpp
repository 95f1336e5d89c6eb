#include "Process.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <map>
#include <mutex>
#include <stdexcept>

extern char** environ;

namespace vrths {

namespace {

using Clock = std::chrono::steady_clock;

// Start times of the running children, for their wall time at the wait.
std::mutex g_startsMutex;
std::map<pid_t, Clock::time_point> g_starts;

}  // namespace

pid_t startProcess(const std::vector<std::string>& argv, const ProcessOptions& options) {
    if (argv.empty()) throw std::invalid_argument("startProcess: no program");
    // Everything the child needs is prepared before fork: between fork and
    // exec only async-signal-safe calls (the parent may have threads).
    std::vector<char*> cargv;
    for (const auto& a : argv) cargv.push_back(const_cast<char*>(a.c_str()));
    cargv.push_back(nullptr);
    std::vector<char*> envp;
    for (char** e = environ; *e; ++e) {
        const bool unset =
            std::any_of(options.unsetEnv.begin(), options.unsetEnv.end(), [e](const std::string& n) {
                return std::strncmp(*e, n.c_str(), n.size()) == 0 && (*e)[n.size()] == '=';
            });
        if (!unset) envp.push_back(*e);
    }
    for (const auto& entry : options.addEnv) envp.push_back(const_cast<char*>(entry.c_str()));
    envp.push_back(nullptr);
    const char* log = options.logFile.empty() ? nullptr : options.logFile.c_str();
    const pid_t parent = ::getpid();

    // The child writes errno here when exec fails; close-on-exec, so a
    // successful exec leaves the parent reading end of file.
    int report[2];
    if (::pipe2(report, O_CLOEXEC) != 0)
        throw std::runtime_error("cannot start " + argv[0] + ": pipe: " + std::strerror(errno));
    const auto start = Clock::now();
    const pid_t pid = ::fork();
    if (pid < 0) {
        const int err = errno;
        ::close(report[0]);
        ::close(report[1]);
        throw std::runtime_error("cannot start " + argv[0] + ": fork: " + std::strerror(err));
    }
    if (pid == 0) {
        ::close(report[0]);
        if (options.dieWithParent) {
            ::prctl(PR_SET_PDEATHSIG, SIGKILL);
            if (::getppid() != parent) ::_exit(127);  // the parent died before prctl
        }
        if (log) {
            const int fd = ::open(log, O_WRONLY | O_CREAT | O_TRUNC, 0644);
            if (fd >= 0) {
                ::dup2(fd, 1);
                ::dup2(fd, 2);
                ::close(fd);
            }
        }
        ::execvpe(cargv[0], cargv.data(), envp.data());
        const int err = errno;
        while (::write(report[1], &err, sizeof err) < 0 && errno == EINTR) {
        }
        ::_exit(127);
    }
    ::close(report[1]);
    int err = 0;
    ssize_t n;
    while ((n = ::read(report[0], &err, sizeof err)) < 0 && errno == EINTR) {
    }
    ::close(report[0]);
    if (n == ssize_t(sizeof err)) {
        while (::waitpid(pid, nullptr, 0) < 0 && errno == EINTR) {
        }
        throw std::runtime_error("cannot run " + argv[0] + ": " + std::strerror(err));
    }
    std::lock_guard<std::mutex> lock(g_startsMutex);
    g_starts[pid] = start;
    return pid;
}

ProcessExit waitProcess(pid_t pid) {
    ProcessExit e;
    int status = 0;
    struct rusage usage {};
    pid_t done;
    while ((done = ::wait4(pid, &status, 0, &usage)) < 0 && errno == EINTR) {
    }
    if (done < 0) return e;
    const auto end = Clock::now();
    e.pid = done;
    if (WIFEXITED(status)) e.exitCode = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) e.signal = WTERMSIG(status);
    e.maxRssKb = usage.ru_maxrss;
    std::lock_guard<std::mutex> lock(g_startsMutex);
    const auto it = g_starts.find(done);
    if (it != g_starts.end()) {
        e.wallSeconds = std::chrono::duration<double>(end - it->second).count();
        g_starts.erase(it);
    }
    return e;
}

ProcessExit runProcess(const std::vector<std::string>& argv, const ProcessOptions& options) {
    return waitProcess(startProcess(argv, options));
}

}  // namespace vrths
