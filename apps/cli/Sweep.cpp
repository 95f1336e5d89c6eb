#include "Sweep.h"

#include "Process.h"
#include "RunSupport.h"
#include "apps/runs/Batch.h"
#include "controllers/loop/Interrupt.h"
#include "models/Numbers.h"

#ifdef VRTHS_HAVE_MPI
#include <mpi.h>
#endif

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <exception>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <thread>

namespace vrths {

namespace {

/// A finished case on the progress line; one that did not end ok also as
/// a line of its own, which a pipe keeps.
void reportCase(Progress& progress, const std::string& id, const std::string& status, size_t done,
                size_t total, const std::string& where) {
    progress.step("sweep", long(done), long(total), "cases" + where + ", last " + id + " " + status);
    if (status != statusName(RunStatus::Ok)) progress.note("sweep: case " + id + " " + status + where);
}

/// The cases of a sweep run as child processes of this binary (--isolate),
/// each started and waited for by the thread that runs it.
class IsolatedCases {
public:
    IsolatedCases(Sweep& sweep, const CommandLine& cl) : m_sweep(sweep), m_cl(cl) {
        char buf[4096];
        const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
        if (n <= 0) throw std::runtime_error("cannot find the vrths binary (/proc/self/exe)");
        m_exe.assign(buf, size_t(n));
    }

    /// Runs case c as `vrths COMMAND ... --out DIR/cases/NNNN` (its
    /// stdout and stderr to log.txt), waits for it and records it; a case a
    /// stop request ended is left unrecorded.
    CaseOutcome run(size_t c) {
        ProcessOptions options;
        options.logFile = m_sweep.caseDir(c) + "/log.txt";
        options.dieWithParent = true;  // dies with the sweep
        // A child never initializes MPI: hide the launcher's environment.
        options.unsetEnv = {"OMPI_COMM_WORLD_SIZE"};
        // The study's keys reach the child on its command line; a study may
        // set keys some of its cases leave unread (Cli.cpp checkUnreadKeys).
        options.addEnv = {std::string(kSweepCaseEnv) + "=1"};
        const pid_t pid = startProcess(args(c), options);
        {
            std::lock_guard<std::mutex> lock(m_mutex);
            m_children.insert(pid);
            if (m_stopping) ::kill(pid, SIGTERM);  // started as the stop came
        }
        const ProcessExit child = waitProcess(pid);
        {
            std::lock_guard<std::mutex> lock(m_mutex);
            m_children.erase(pid);
        }
        if (interruptSignal()) {
            m_sweep.discardUnfinished(c);
            CaseOutcome o;
            o.interrupted = true;
            return o;
        }
        return m_sweep.recordProcess(c, ExitStatus(child.status()), child.signal);
    }

    /// Sends SIGTERM to the running children and to any started from now on.
    void stopAll() {
        std::lock_guard<std::mutex> lock(m_mutex);
        m_stopping = true;
        for (pid_t p : m_children) ::kill(p, SIGTERM);
    }

    /// Calls work() while a thread watches for a stop request (Interrupt.h)
    /// and then stops the children: the stop request is the sweep's one
    /// signal mechanism, and a child is a process of its own.
    void whileWatching(const std::function<void()>& work) {
        std::atomic<bool> finished{false};
        std::thread watcher([&] {
            while (!finished.load()) {
                if (interruptSignal()) {
                    stopAll();
                    return;
                }
                std::this_thread::sleep_for(std::chrono::milliseconds(50));
            }
        });
        const auto stopWatching = [&] {
            finished = true;
            watcher.join();
        };
        try {
            work();
        } catch (...) {
            stopWatching();
            throw;
        }
        stopWatching();
    }

private:
    /// The child's command line: the same configuration as the in-process
    /// case (defaults, --config FILE, [base], the axis values).
    std::vector<std::string> args(size_t c) const {
        const Study& s = m_sweep.study();
        std::vector<std::string> a{m_exe, commandName(s.command)};
        for (const auto& p : m_cl.plugins) a.insert(a.end(), {"--plugin", p});
        if (!m_cl.configFile.empty()) a.insert(a.end(), {"--config", m_cl.configFile});
        for (const auto& [k, v] : s.base)  // sweep.* is the sweep's, not the case's (a run refuses it)
            if (k.rfind("sweep.", 0) != 0) a.insert(a.end(), {"--" + k, v});
        for (const auto& [k, v] : s.caseValues(c)) a.insert(a.end(), {"--" + k, v});
        if (s.compareStandard) a.push_back("--compare-standard");
        a.insert(a.end(), {"--out", m_sweep.caseDir(c)});
        return a;
    }

    Sweep& m_sweep;
    const CommandLine& m_cl;
    std::string m_exe;
    std::mutex m_mutex;  // m_children, m_stopping
    std::set<pid_t> m_children;
    bool m_stopping = false;
};

/// Ends an interrupted sweep: says how far it got and ends by the signal
/// (a shell reports 128 + its number), writing no table.
[[noreturn]] void endByInterrupt(int sig, size_t done, size_t total, bool resumable) {
    std::fprintf(stderr, "sweep: interrupted; %zu/%zu cases finished (%s)\n", done, total,
                 resumable
                     ? "start it again to resume"
                     : "sweep.save = summary keeps nothing of a case: started again it runs every case");
    std::fflush(stderr);
    ::signal(sig, SIG_DFL);
    ::raise(sig);
    std::_Exit(128 + sig);
}

/// Runs the pending cases on this machine, `workers` at a time: in this
/// process, or (iso) as child processes.
void runLocal(Sweep& sweep, IsolatedCases* iso, const std::vector<size_t>& pending, int workers,
              size_t alreadyDone) {
    installInterruptHandlers();
    Progress progress;
    size_t done = alreadyDone;
    const size_t total = sweep.numCases();
    CaseRunner run;
    if (iso) run = [iso](size_t c) { return iso->run(c); };
    const auto cases = [&] {
        runSweepCases(
            sweep, pending, workers,
            [&](size_t c, CaseOutcome& o, size_t running) {
                if (o.interrupted) return;
                ++done;
                reportCase(progress, sweep.caseId(c), o.status, done, total,
                           ", " + std::to_string(running) + " running");
            },
            run);
    };
    if (iso)
        iso->whileWatching(cases);
    else
        cases();
    progress.finish();
    if (const int sig = interruptSignal())
        endByInterrupt(sig, done, total, sweep.output().save != SaveMode::Summary);
}

#ifdef VRTHS_HAVE_MPI
constexpr int kTagRequest = 1, kTagMetrics = 2, kTagWork = 3;

/// Waits for a message without spinning: Open MPI's blocking receive polls
/// and would take a whole core from the cases (rank 0 mostly waits). False
/// when a stop was requested first.
bool awaitMessage(int source, int tag, MPI_Status& st) {
    for (int flag = 0;;) {
        MPI_Iprobe(source, tag, MPI_COMM_WORLD, &flag, &st);
        if (flag) return true;
        if (interruptSignal()) return false;
        ::usleep(500);
    }
}

// A worker rank's message to rank 0 (tag kTagRequest): {case id or -1, its
// exit status, 1 to be sent a case id (-1: none left) or 0}, followed for a
// case by its metrics text (kTagMetrics). {-1, 0, 0} ends the rank.

/// Rank 0: hands out the pending case ids on request (dynamic load
/// balancing), collects each case's exit code and metrics text.
void mpiMaster(Sweep& sweep, const std::vector<size_t>& pending, int ranks, size_t alreadyDone) {
    installInterruptHandlers();
    Progress progress;
    size_t next = 0, done = alreadyDone;
    int active = ranks - 1;
    const auto stop = [&] {
        progress.finish();
        endByInterrupt(interruptSignal(), done, sweep.numCases(), sweep.output().save != SaveMode::Summary);
    };
    while (active > 0) {
        long msg[3];
        MPI_Status st;
        if (!awaitMessage(MPI_ANY_SOURCE, kTagRequest, st)) stop();
        const int worker = st.MPI_SOURCE;
        MPI_Recv(msg, 3, MPI_LONG, worker, kTagRequest, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (msg[0] >= 0) {
            int len = 0;
            MPI_Status ms;
            if (!awaitMessage(worker, kTagMetrics, ms)) stop();
            MPI_Get_count(&ms, MPI_CHAR, &len);
            std::string text(size_t(len), '\0');
            MPI_Recv(text.data(), len, MPI_CHAR, worker, kTagMetrics, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
            const size_t c = size_t(msg[0]);
            sweep.recordReport(c, exitStatusOf(double(msg[1])), text);
            ++done;
            reportCase(progress, sweep.caseId(c), sweep.statusText(c), done, sweep.numCases(),
                       " on rank " + std::to_string(worker));
        }
        if (msg[2]) {
            long work = -1;
            if (next < pending.size()) {
                work = long(pending[next++]);
                sweep.prepareCase(size_t(work));
            }
            MPI_Send(&work, 1, MPI_LONG, worker, kTagWork, MPI_COMM_WORLD);
        } else if (msg[0] < 0) {
            --active;
        }
    }
    progress.finish();
    if (interruptSignal()) stop();
}

/// Ranks >= 1: keeps up to `workers` cases running on the run API's pool
/// (parallelFor over `workers` slots, on a thread of its own: each slot runs
/// the case ids this thread receives), asking rank 0 for a case whenever one
/// finishes; only this thread calls MPI.
void mpiWorker(Sweep& sweep, IsolatedCases* iso, int workers) {
    installInterruptHandlers();
    std::mutex mutex;  // todo, finished, closing, poolEnded, failure
    std::condition_variable changed;
    std::deque<size_t> todo;
    std::deque<std::pair<size_t, CaseOutcome>> finished;
    bool closing = false, poolEnded = false;
    std::exception_ptr failure;
    const auto slot = [&](size_t) {
        for (;;) {
            size_t c = 0;
            {
                std::unique_lock<std::mutex> lock(mutex);
                changed.wait(lock, [&] { return !todo.empty() || closing; });
                if (todo.empty()) return true;
                c = todo.front();
                todo.pop_front();
            }
            CaseOutcome o;
            o.interrupted = true;  // a case received as the stop came does not run
            if (!interruptSignal()) {
                try {
                    sweep.prepareOnWorker(c);
                    o = iso ? iso->run(c) : sweep.runInProcess(c);
                } catch (...) {  // the sweep's own files: the rank stops
                    std::lock_guard<std::mutex> lock(mutex);
                    if (!failure) failure = std::current_exception();
                    o.interrupted = true;
                }
            }
            std::lock_guard<std::mutex> lock(mutex);
            finished.push_back({c, std::move(o)});
            changed.notify_all();
        }
    };
    std::thread pool([&] {
        parallelFor(size_t(workers), workers, slot);  // a slot never throws
        std::lock_guard<std::mutex> lock(mutex);
        poolEnded = true;
        changed.notify_all();
    });

    size_t inFlight = 0;
    bool exhausted = false;
    const auto stopping = [&] {
        std::lock_guard<std::mutex> lock(mutex);
        return interruptSignal() || failure;
    };
    const auto send = [&](long c, int code, const std::string& text) {
        const bool want = !exhausted && !stopping();
        long msg[3] = {c, long(code), want ? 1L : 0L};
        MPI_Send(msg, 3, MPI_LONG, 0, kTagRequest, MPI_COMM_WORLD);
        if (c >= 0) MPI_Send(text.data(), int(text.size()), MPI_CHAR, 0, kTagMetrics, MPI_COMM_WORLD);
        if (!want) return;
        MPI_Status st;
        long id = -1;
        if (awaitMessage(0, kTagWork, st))
            MPI_Recv(&id, 1, MPI_LONG, 0, kTagWork, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (id < 0) {
            exhausted = true;
            return;
        }
        std::lock_guard<std::mutex> lock(mutex);
        todo.push_back(size_t(id));
        ++inFlight;
        changed.notify_all();
    };
    const auto fill = [&] {
        while (!exhausted && inFlight < size_t(workers) && !stopping()) send(-1, 0, "");
    };
    fill();
    bool childrenStopped = false;
    while (inFlight > 0) {
        std::pair<size_t, CaseOutcome> f;
        {
            std::unique_lock<std::mutex> lock(mutex);
            while (finished.empty() && !poolEnded) {
                changed.wait_for(lock, std::chrono::milliseconds(50));
                if (iso && interruptSignal() &&
                    !childrenStopped) {  // isolated cases: their children stop too
                    iso->stopAll();
                    childrenStopped = true;
                }
            }
            if (finished.empty()) break;  // a stop request came before any slot started
            f = std::move(finished.front());
            finished.pop_front();
        }
        --inFlight;
        if (f.second.interrupted) continue;
        send(long(f.first), int(f.second.exitCode), f.second.metricsText);
        fill();
    }
    {
        std::lock_guard<std::mutex> lock(mutex);
        closing = true;
    }
    changed.notify_all();
    pool.join();
    if (failure) std::rethrow_exception(failure);
    if (const int sig = interruptSignal()) {
        ::signal(sig, SIG_DFL);
        ::raise(sig);
        std::_Exit(128 + sig);
    }
    long bye[3] = {-1, 0, 0};
    MPI_Send(bye, 3, MPI_LONG, 0, kTagRequest, MPI_COMM_WORLD);
}
#endif

/// Whether --KEY is on the command line (sweep.save and output.mat there win
/// over [base] and --config FILE).
bool onCommandLine(int argc, char** argv, const std::string& key) {
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--" + key || a.rfind("--" + key + "=", 0) == 0) return true;
    }
    return false;
}

}  // namespace

ExitStatus sweepCommand(const CommandLine& cl, int argc, char** argv) {
    if (cl.study.empty()) throw ConfigError("study", "", "vrths sweep needs --study FILE");
    Study study = readStudy(cl.study);
    const int workers = cl.workers > 0 ? cl.workers : availableWorkers();
    // Every case starts from the defaults, --config FILE and the keys on the
    // command line (which win over the file, as in every command); [base]
    // and its axis values go on top (as on a child's command line). A key the
    // study sets itself would be overridden there: refused, not ignored.
    Config base;
    std::set<std::string> baseKeys;  // what --config FILE and the command line set
    if (!cl.configFile.empty()) applyConfigFile(cl.configFile, base, &baseKeys);
    for (const std::string& key : cl.givenKeys) {
        if (key == "sweep.save" || key == "output.mat" || !onCommandLine(argc, argv, key)) continue;
        if (const char* section = study.sectionSetting(key))
            throw ConfigError(key, cl.config.getString(key),
                              std::string("the study sets it in its [") + section + "] (" + cl.study +
                                  "), which a case applies over the command line: change it there");
        base.set(key, cl.config.getString(key));
        baseKeys.insert(key);
    }
    SweepOutput out;
    out.dir = cl.out.empty() ? "runs/sweep" : cl.out;
    out.save = onCommandLine(argc, argv, "sweep.save") ? saveModeOf(cl.config.getString("sweep.save"))
                                                       : saveModeOf(study, base);
    out.mat =
        onCommandLine(argc, argv, "output.mat") ? cl.config.getFlag("output.mat") : writesMatOf(study, base);
    out.configHeader = pluginHeader(cl);
    out.childProcesses = cl.isolate;
    Sweep sweep(std::move(study), std::move(base), out,
                std::move(baseKeys));  // every case checked: before any output

    int rank = 0, ranks = 1;
    bool mpi = false;
    // Under mpirun with more than one rank (Open MPI names the world's size).
    const char* worldSize = std::getenv("OMPI_COMM_WORLD_SIZE");
    const bool underMpirun = worldSize && readInteger(worldSize).value_or(0) > 1;
#ifdef VRTHS_HAVE_MPI
    // Only under mpirun, and only for the sweep command.
    if (underMpirun) {
        int provided = 0;  // a worker rank's pool threads never call MPI
        MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
        MPI_Comm_rank(MPI_COMM_WORLD, &rank);
        MPI_Comm_size(MPI_COMM_WORLD, &ranks);
        mpi = true;
    }
#else
    if (underMpirun)
        throw std::runtime_error("this vrths was built without MPI: run the sweep without mpirun");
#endif

    std::optional<IsolatedCases> isolated;
    if (cl.isolate) isolated.emplace(sweep, cl);
    IsolatedCases* iso = isolated ? &*isolated : nullptr;
    if (rank == 0) {
        sweep.createDirectory(cl.study);
        const std::vector<size_t> pending = sweep.pendingCases();
        const size_t already = sweep.numCases() - pending.size();
        std::fprintf(
            stderr, "sweep: %zu cases of vrths %s, %zu finished before, %zu to run on %s\n", sweep.numCases(),
            commandName(sweep.study().command), already, pending.size(),
            (mpi ? std::to_string(ranks - 1) + " MPI worker rank(s) x " + std::to_string(workers) +
                       (cl.isolate ? " isolated worker(s)" : " worker thread(s)")
                 : std::to_string(workers) + (cl.isolate ? " local isolated worker(s)" : " local worker(s)"))
                .c_str());
#ifdef VRTHS_HAVE_MPI
        if (mpi)
            mpiMaster(sweep, pending, ranks, already);
        else
#endif
            runLocal(sweep, iso, pending, workers, already);
        sweep.writeTables(cl.study);
        std::string line;
        for (const auto& [s, n] : sweep.statusCounts()) line += " " + std::to_string(n) + " " + s;
        std::printf("sweep: %zu cases:%s -> %s/results.csv, %s/summary.md\n", sweep.numCases(), line.c_str(),
                    out.dir.c_str(), out.dir.c_str());
    }
#ifdef VRTHS_HAVE_MPI
    else {
        mpiWorker(sweep, iso, workers);
    }
    if (mpi) MPI_Finalize();
#endif
    return kExitOk;
}

}  // namespace vrths
