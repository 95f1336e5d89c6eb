#include "Excitation.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "TableMetrics.h"

namespace vrths {

namespace {

// Stream tag of the multisine's phases: its random numbers differ from the
// sensor noise's of the same run.seed.
constexpr unsigned long kMultisineStream = 0x6d756c7469736e65UL;

constexpr NamedValue<ExcitationKind> kExcitations[] = {{ExcitationKind::Chirp, "chirp"},
                                                       {ExcitationKind::Multisine, "multisine"},
                                                       {ExcitationKind::Prbs, "prbs"}};

}  // namespace

ExcitationKind excitationKindOf(const std::string& name) { return valueOf(kExcitations, "signal", name); }

const char* excitationName(ExcitationKind kind) { return nameOf(kExcitations, kind); }

const ParamList<ExcitationParams>& ExcitationParams::params() {
    using E = ExcitationParams;  // the fields' initializers (Excitation.h) are the defaults, written once
    constexpr auto positive = ParamCheck::Positive;
    static const auto list =
        ParamList<E>()
            .real("excite.amplitude", &E::amplitude, "m",
                  "excite: amplitude (chirp, multisine peak, prbs level)", positive)
            .real("excite.f0", &E::f0, "Hz", "excite: lowest frequency of the excitation band", positive)
            .real("excite.f1", &E::f1, "Hz", "excite: highest frequency of the excitation band", positive)
            .real("excite.duration", &E::duration, "s", "excite: length of the identification record",
                  positive)
            .real("excite.period", &E::period, "s",
                  "excite: period of the multisine (its lines are 1/period apart)", positive)
            .integer("excite.table", &E::table, "-",
                     "excite: the table driven (specimen = car): 0 every table, i table i alone (the "
                     "others' references 0)",
                     ParamCheck::NonNegative);
    return list;
}

ExcitationParams ExcitationParams::fromConfig(const Config& cfg) {
    const ExcitationParams p = params().read(cfg);
    if (!(p.f1 > p.f0))
        throw ConfigError("excite.f1", cfg.getString("excite.f1"),
                          "must be above excite.f0 = " + cfg.getString("excite.f0"));
    return p;
}

std::vector<double> excitationSamples(ExcitationKind kind, const ExcitationParams& p, long n, double Ts,
                                      unsigned long seed) {
    std::vector<double> x(size_t(std::max(n, 0L)));
    const double pi = 3.14159265358979323846;
    if (kind == ExcitationKind::Chirp) {
        // phi(t) = 2 pi f0 T / ln(f1/f0) * ((f1/f0)^(t/T) - 1): dphi/dt = 2 pi f(t).
        const double r = std::log(p.f1 / p.f0);
        for (size_t k = 0; k < x.size(); ++k) {
            const double t = double(k) * Ts;
            x[k] = p.amplitude * std::sin(2 * pi * p.f0 * p.duration / r * std::expm1(r * t / p.duration));
        }
        return x;
    }
    if (kind == ExcitationKind::Multisine) {
        const long np = std::max(2L, std::lround(p.period / Ts));
        const double df = 1.0 / (double(np) * Ts);
        std::mt19937_64 rng(seed ^ kMultisineStream);
        std::uniform_real_distribution<double> phase(0.0, 2 * pi);
        std::vector<double> one(size_t(np), 0.0);
        for (long j = 1; double(j) * df <= p.f1 && j < np / 2; ++j) {
            if (double(j) * df < p.f0) continue;  // below the band
            const double ph = phase(rng);
            for (long k = 0; k < np; ++k)
                one[size_t(k)] += std::cos(2 * pi * double(j * k % np) / double(np) + ph);
        }
        double peak = 0;
        for (double v : one) peak = std::max(peak, std::abs(v));
        for (size_t k = 0; k < x.size(); ++k)
            x[k] = peak > 0 ? p.amplitude * one[k % size_t(np)] / peak : 0.0;
        return x;
    }
    // PRBS: x^15 + x^14 + 1, a maximum-length register (period 2^15 - 1).
    // Any nonzero state lies on the one cycle of 32767 states: the seed picks
    // where the record starts on it (a multiplicative hash spreads nearby
    // seeds apart).
    unsigned reg = unsigned((seed * 2654435761UL) % 32767UL) + 1U;
    const auto clock = [&reg] {
        const unsigned bit = ((reg >> 14) ^ (reg >> 13)) & 1U;
        reg = ((reg << 1) | bit) & 0x7fffU;
    };
    const long hold = std::max(1L, std::lround(1.0 / (2.5 * p.f1 * Ts)));
    for (size_t k = 0; k < x.size(); ++k) {
        if (k > 0 && long(k) % hold == 0) clock();
        x[k] = (reg & 1U) ? p.amplitude : -p.amplitude;
    }
    return x;
}

Config excitationCaseConfig(const Config& cfg) {
    const ExcitationParams p = ExcitationParams::fromConfig(cfg);  // validates the excite.* keys first
    const int tables = PlantParams::fromConfig(cfg).numTables();
    if (p.table > tables)
        throw ConfigError("excite.table", cfg.getString("excite.table"),
                          "names a table beyond the plant's " + std::to_string(tables));
    Config c = cfg;
    for (const std::string name : {"duration", "f0", "f1", "table"})
        c.set("chirp." + name, cfg.getString("excite." + name));
    return c;
}

std::string excitationConfigHeader(ExcitationKind kind) {
    return std::string("# vrths excite --signal ") + excitationName(kind) + "\n";
}

RunResult runExcitation(const Config& cfg, ExcitationKind kind, const RunOutput& out,
                        const ProgressCallback& progress) {
    const ExcitationParams p = ExcitationParams::fromConfig(cfg);
    const Case c = Case::chirp(excitationCaseConfig(cfg));
    const std::vector<double> x = excitationSamples(kind, p, c.lastSample() + 1, c.engine().samplePeriod(),
                                                    static_cast<unsigned long>(cfg.getInt("run.seed")));
    // x_e[k] at sample k, the last value beyond the end.
    DrivenTables reference(
        [&x](long k, double) { return x.empty() ? 0.0 : x[size_t(std::clamp(k, 0L, long(x.size()) - 1))]; },
        size_t(c.plant().numTables()), p.table);
    RunHooks hooks;
    hooks.reference = &reference;
    hooks.referenceName = std::string("excite:") + excitationName(kind);
    return c.run(out, progress, hooks);
}

}  // namespace vrths
