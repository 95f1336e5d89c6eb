#include "RunStatus.h"

#include <ostream>

#include "Config.h"

namespace vrths {

namespace {

constexpr NamedValue<RunStatus> kNames[] = {
    {RunStatus::Ok, "ok"},
    {RunStatus::Interlock, "interlock"},
    {RunStatus::Interrupted, "interrupted"},
    {RunStatus::Failed, "failed"},
    {RunStatus::BadInput, "bad-input"},
    {RunStatus::Error, "error"},
    {RunStatus::Crashed, "crashed"},
    {RunStatus::NotRun, "not-run"},
};

}  // namespace

const char* statusName(RunStatus status) { return nameOf(kNames, status); }

std::optional<RunStatus> statusFromName(const std::string& name) {
    for (const auto& n : kNames)
        if (name == n.name) return n.value;
    return std::nullopt;
}

std::ostream& operator<<(std::ostream& os, RunStatus status) { return os << statusName(status); }

}  // namespace vrths
