#include "Manual.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include "Cli.h"
#include "apps/runs/AllParameters.h"

namespace vrths {

namespace {

/// The words, each after `prefix`, between separators.
std::string joined(const std::vector<std::string>& words, const std::string& prefix = "",
                   const std::string& separator = " ") {
    std::string s;
    for (const auto& w : words) s += (s.empty() ? "" : separator) + prefix + w;
    return s;
}

/// Text as roff reads it literally: backslashes and hyphens escaped, a
/// line that would start with a control character (. or ') guarded.
std::string roff(const std::string& text) {
    std::string out;
    bool lineStart = true;
    for (const char c : text) {
        if (lineStart && (c == '.' || c == '\'')) out += "\\&";
        if (c == '\\')
            out += "\\e";
        else if (c == '-')
            out += "\\-";
        else
            out += c;
        lineStart = c == '\n';
    }
    return out;
}

/// "[a], [b], run selection": the sections of the keys in docs.
std::string keySections(const std::vector<OptionDoc>& docs) {
    std::vector<std::string> sections;
    for (const auto& d : docs) {
        if (!d.isKey) continue;
        const auto dot = d.name.find('.');
        const std::string sec =
            dot == std::string::npos ? "run selection" : "[" + d.name.substr(0, dot) + "]";
        if (std::find(sections.begin(), sections.end(), sec) == sections.end()) sections.push_back(sec);
    }
    std::string s;
    for (const auto& sec : sections) s += (s.empty() ? "" : ", ") + sec;
    return s;
}

}  // namespace

std::string bashCompletion() {
    declareAllParameters();
    std::vector<std::string> names;
    for (const auto& c : commands()) names.push_back(c.name);
    std::ostringstream os;
    os << "# bash completion of vrths (commands, options, keys, controllers and choices),\n"
          "# generated from its command table by `vrths completion`.\n"
          "_vrths() {\n"
          "    local cur=${COMP_WORDS[COMP_CWORD]} prev=\n"
          "    [ \"$COMP_CWORD\" -gt 0 ] && prev=${COMP_WORDS[COMP_CWORD-1]}\n"
          "    # --key=value: bash splits the word at '='\n"
          "    if [ \"$cur\" = \"=\" ]; then\n"
          "        cur=\n"
          "    elif [ \"$prev\" = \"=\" ] && [ \"$COMP_CWORD\" -gt 1 ]; then\n"
          "        prev=${COMP_WORDS[COMP_CWORD-2]}\n"
          "    fi\n"
          "    if [ \"$COMP_CWORD\" -le 1 ]; then\n"
          "        case $cur in\n"
          "            -*) COMPREPLY=($(compgen -W \"--help --version\" -- \"$cur\")) ;;\n"
          "            *) COMPREPLY=($(compgen -W \""
       << joined(names)
       << "\" -- \"$cur\")) ;;\n"
          "        esac\n"
          "        return\n"
          "    fi\n"
          "    case $prev in\n";
    // The values of every option with a closed list of them, then the
    // flags (an option follows them), then any other option: its value is
    // free (a number, a file: readline's default completion).
    std::map<std::string, std::vector<std::string>> closed;
    std::set<std::string> flags;
    for (const auto& d : optionDocs(nullptr)) {
        if (!d.values.empty()) closed[d.name] = d.values;
        if (d.value.empty()) flags.insert(d.name);
    }
    for (const auto& [name, values] : closed)
        os << "        --" << name << ") COMPREPLY=($(compgen -W \"" << joined(values)
           << "\" -- \"$cur\")); return ;;\n";
    os << "        -h|" << joined(std::vector<std::string>(flags.begin(), flags.end()), "--", "|")
       << ") ;;\n";
    os << "        --*) COMPREPLY=(); return ;;\n"
          "    esac\n"
          "    local opts=\n"
          "    case ${COMP_WORDS[1]} in\n";
    for (const auto& c : commands()) {
        std::vector<std::string> opts;
        for (const auto& d : optionDocs(&c)) opts.push_back(d.name);
        os << "        " << c.name << ") opts=\"" << joined(opts, "--") << "\" ;;\n";
    }
    os << "    esac\n"
          "    COMPREPLY=($(compgen -W \"$opts\" -- \"$cur\"))\n"
          "}\n"
          "complete -o default -F _vrths vrths\n";
    return os.str();
}

std::string manPage() {
    declareAllParameters();
    std::ostringstream os;
    os << ".\\\" The vrths manual page, generated from its command table by `vrths man`.\n"
       << ".TH VRTHS 1 \"\" \"vrths " << VRTHS_VERSION << "\" \"User Commands\"\n"
       << ".SH NAME\nvrths \\- virtual real\\-time hybrid simulation of vehicle\\-bridge coupling on a "
          "hydraulic shaking table\n"
       << ".SH SYNOPSIS\n.B vrths\n.I COMMAND\n.RI [ options ]\n"
       << ".SH DESCRIPTION\n"
       << roff(
              "vrths runs a hydraulic shaking table (a Simbody plant, or the Eigen reference model) under a "
              "table controller in a sampled loop, alone (the chirp test) or as the transfer system of a "
              "vehicle-bridge RTHS run, and reports its tracking metrics.\n")
       << ".PP\n"
       << roff(overviewNotes()) << ".SH COMMANDS\n";
    for (const auto& c : commands()) {
        const std::vector<OptionDoc> docs = optionDocs(&c);
        std::vector<std::string> generic;
        for (const auto& d : docs)
            if (!d.isKey) generic.push_back(d.name);
        os << ".TP\n.B " << c.name << "\n" << roff(c.help) << "\n";
        if (!c.details.empty()) os << ".br\n.nf\n" << roff(c.details) << ".fi\n";
        os << ".br\n" << roff("options: " + joined(generic, "--")) << "\n";
        if (const std::string sections = keySections(docs); !sections.empty())
            os << ".br\n" << roff("keys: " + sections) << "\n";
    }
    os << ".SH OPTIONS\n";
    for (const auto& d : optionDocs(nullptr)) {
        if (d.isKey) continue;
        os << ".TP\n"
           << (d.value.empty() ? ".B " : ".BI ") << roff("--" + d.name)
           << (d.value.empty() ? "" : " \" " + roff(d.value) + "\"") << "\n"
           << roff(d.help) << "\n";
    }
    os << ".SH PARAMETERS\n"
       << roff(
              "Every key is an option --KEY V and, in a --config FILE, the line `name = V` in the section "
              "before its dot ([table] kp = 0.25 is --table.kp 0.25). A command's --help lists the keys it "
              "reads, with the defaults it applies.\n");
    for (const auto& d : optionDocs(nullptr)) {
        if (!d.isKey) continue;
        os << ".TP\n.BI " << roff("--" + d.name) << " \" V\"\n" << roff(d.help) << "\n";
    }
    os << ".SH EXIT STATUS\n"
       << ".TP\n0\nok\n.TP\n1\nany other error (a write that failed, an engine that threw)\n"
       << ".TP\n2\nbad input: the message names the key and the value; nothing is written\n"
       << ".TP\n3\nstopped early: an interlock tripped or the numerics failed (the recorded samples are "
          "kept)\n"
       << ".TP\n128 + N\ninterrupted by signal N (SIGINT 130, SIGTERM 143; outputs written)\n"
       << ".SH SEE ALSO\n"
       << roff(
              "The documentation in the source tree: README.md, docs/MODEL.md (the equations), "
              "docs/PARAMETERS.md (every key), docs/PYTHON.md (the Python module vrths). The MATLAB/Octave "
              "toolbox is installed in share/vrths/matlab.\n");
    return os.str();
}

int showManPage() {
    const std::string page = manPage();
    // Raw roff is unreadable on a terminal; man(1) formats it (and pages it).
    if (isatty(STDOUT_FILENO) && std::system("command -v man >/dev/null 2>&1") == 0) {
        if (FILE* pipe = popen("man -l -", "w")) {
            const bool written = std::fwrite(page.data(), 1, page.size(), pipe) == page.size();
            if (pclose(pipe) == 0 && written) return 0;
        }
    }
    return std::fwrite(page.data(), 1, page.size(), stdout) == page.size() ? 0 : 1;
}

}  // namespace vrths
