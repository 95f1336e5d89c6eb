// A controller plug-in that fails on purpose, for the tests of what a sweep
// and a run keep when a plug-in crashes (tests/test_survive.cpp). Built with
// the tests only, never installed; its keys exist only when it is loaded
// (`--plugin .../libvrths_test_crash.so`), so `vrths config` and the
// parameter docs do not list them.
//
// controller = crash passes every sample to crash.inner (default outer) and,
// once it has computed crash.after_samples samples, fails as crash.mode says:
//   none   never (the inner controller's results, byte for byte)
//   segv   a write through a null pointer (SIGSEGV)
//   abort  std::abort() (SIGABRT)
//   throw  a C++ exception from update(), which the C ABI's wrapper turns
//          into VRTHS_FAILED and its message (the loop's controller.error)

#include <csignal>
#include <cstdlib>
#include <memory>
#include <stdexcept>

#include "controllers/plugin/vrths_plugin.hpp"

namespace {

using namespace vrths::plugin;

enum class CrashMode { None, Segv, Abort, Throw };

class CrashingController : public Controller {
public:
    CrashingController(std::unique_ptr<Inner> inner, CrashMode mode, long afterSamples)
        : m_inner(std::move(inner)), m_mode(mode), m_after(afterSamples) {}

    double update(double x_ref, const Measurement& y) override {
        if (m_samples++ >= m_after) fail();
        return m_inner->update(x_ref, y);
    }

    std::string checkReference(double maxFrequencyHz) const override {
        return m_inner->checkReference(maxFrequencyHz);
    }
    std::vector<std::string> signalNames() const override { return m_inner->signalNames(); }
    void signalValues(double* out, size_t n) const override { m_inner->signalValues(out, n); }

private:
    // A real invalid store, as a faulty plug-in makes; UBSan (the sanitized
    // build) would stop it as undefined behaviour before it faults.
    __attribute__((no_sanitize("undefined"))) void fail() const {
        switch (m_mode) {
            case CrashMode::None:
                return;
            case CrashMode::Segv: {
                volatile int* nowhere = nullptr;
                *nowhere = 1;
                std::raise(SIGSEGV);  // should the store not fault
                return;
            }
            case CrashMode::Abort:
                std::abort();
            case CrashMode::Throw:
                throw std::runtime_error("crash.mode = throw");
        }
    }

    std::unique_ptr<Inner> m_inner;
    CrashMode m_mode;
    long m_after;
    long m_samples = 0;
};

Registration crash() {
    return {"crash",
            "test plug-in: crash.inner, failing on purpose after crash.after_samples samples (crash.mode)",
            {Param::choice("crash.mode", "segv", {"none", "segv", "abort", "throw"},
                           "how it fails: none|segv|abort|throw"),
             Param::integer("crash.after_samples", 100, "-", "samples computed before it fails",
                            Check::NonNegative),
             Param::text("crash.inner", "outer", "-", "the controller it runs until then", Check::NonEmpty)},
            [](const Context& ctx) -> std::unique_ptr<Controller> {
                const std::string inner = ctx.text("crash.inner");
                if (inner == "crash") throw ConfigError("crash.inner", inner, "cannot wrap itself");
                const std::string m = ctx.text("crash.mode");
                const CrashMode mode = m == "none"    ? CrashMode::None
                                       : m == "segv"  ? CrashMode::Segv
                                       : m == "abort" ? CrashMode::Abort
                                                      : CrashMode::Throw;
                return std::make_unique<CrashingController>(ctx.controller(inner), mode,
                                                            ctx.integer("crash.after_samples"));
            }};
}

}  // namespace

VRTHS_PLUGIN(crash)
