#pragma once
// A study: the keys and values a sweep varies, and its cases, one value per
// axis each. Read from the study file of `vrths sweep --study FILE` (its
// format: docs/SWEEPS.md), or built by a program (Python's vrths.sweep); either way
// expandStudy makes the cases, the one grid and random expansion. Running
// and recording the cases is Sweep.h's. Here, below the CLI, so the reader
// of this outside input is callable without Boost.Program_options (the fuzz
// harnesses of tests/fuzz call it on arbitrary bytes).
//
// Bounded for any input: at most maxCases cases (a grid's product, random
// mode's samples, a range's values); every message is a ConfigError of one
// printable line quoting input through oneLine (models/Text.h).

#include <cstddef>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "Run.h"

namespace vrths {

/// One axis of a study: a key and its values (as strings, validated), or a
/// continuous range for random mode.
struct StudyAxis {
    std::string key;
    std::vector<std::string> values;  ///< grid values (empty for a continuous range)
    bool continuous = false;          ///< random mode, a:b without step
    double lo = 0, hi = 0;            ///< the continuous range
    bool integer = false;             ///< the key is an integer
};

/// A key that follows an axis ([linked] `table.scale = tables: 8,4,2`): in
/// each case the value at the place of that axis's value (the car's table
/// sized to its load on 1, 2, 4 tables). Not a column of its own.
struct StudyLink {
    std::string key;
    size_t axis = 0;                  ///< index in Study::axes
    std::vector<std::string> values;  ///< one per value of that axis
};

struct Study {
    std::string source;                                     ///< what it was read from (messages)
    std::vector<std::pair<std::string, std::string>> base;  ///< [base], in file order
    std::vector<StudyAxis> axes;                            ///< [axes], in file order
    std::vector<StudyLink> links;                           ///< [linked], in file order
    std::string mode = "grid";
    long samples = 0;
    unsigned long seed = 1;
    /// What each case runs: chirp, vbi or seismic (the RTHS benchmark's
    /// case, apps/runs/Seismic.h, with `vrths seismic`'s defaults for the
    /// keys the study and the sweep's base do not set: Sweep::caseConfig).
    CaseCommand command = CaseCommand::Vbi;
    bool compareStandard = false;
    /// The cases: each one value per axis (same order as axes).
    std::vector<std::vector<std::string>> cases;
    /// Case c's own keys and values: each axis's, then each link's.
    std::vector<std::pair<std::string, std::string>> caseValues(size_t c) const;
    /// The section that sets key: "base", "axes", "linked", or null.
    const char* sectionSetting(const std::string& key) const;
};

/// Most cases a study may have (and values an axis may have).
constexpr std::size_t kMaxStudyCases = 1000000;

/// Makes s.cases from s.axes, s.mode, s.samples and s.seed: in grid mode
/// every combination, the first axis varying slowest; in random mode
/// s.samples cases, each axis drawn independently (mt19937_64 seeded by
/// s.seed: the same draws on every platform). ConfigError (naming s.source)
/// for a grid of more than maxCases cases or random mode without samples.
void expandStudy(Study& s, std::size_t maxCases = kMaxStudyCases);

/// Adds the [linked] entry `key = text` (text: `AXIS: v1,v2,...`, one value
/// per value of AXIS, a listed axis of s.axes; key in neither s.base nor
/// s.axes nor s.links; each value checked) to s. ConfigError naming key and
/// text, `where` appended to the message (a file's place, or "").
void linkStudyKey(Study& s, const std::string& key, const std::string& text, const std::string& where);

/// Parses the text of a study file (`source` names it in messages) and
/// expands its cases; throws ConfigError naming the bad section, key or
/// value. Each key is checked; the cases' configurations are checked by the
/// sweep that runs them, on top of its base (Sweep.h). maxCases (at most
/// kMaxStudyCases) bounds the cases, samples and axis values.
Study parseStudy(const std::string& text, const std::string& source, std::size_t maxCases = kMaxStudyCases);

/// parseStudy on the file at path; ConfigError on key "study" if it is not a
/// regular file or cannot be read.
Study readStudy(const std::string& path);

}  // namespace vrths
