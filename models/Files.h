#pragma once
// Reading a whole file: the one reader of the text files vrths takes whole
// (--config INI files, study files, a run's config.ini and metrics.json).
//
// Writing a file at a path a user named: the one rule every writer follows
// (writeFileAtomically and CsvStream, models/TimeSeries.h; the MAT-files,
// apps/runs/MatFile.h), outputTargetOf below. A regular file (or a new one)
// is replaced whole: PATH.part, synced, renamed over PATH, so a reader never
// sees it half-written. Anything else that exists there — a character or
// block device (/dev/null), a FIFO, a socket, a terminal, /dev/stdout — is
// written through, opened and written in place: a device is never replaced
// by a regular file, and a write it refuses (/dev/full: ENOSPC) is an error
// naming it. A symbolic link is followed, never replaced: its target is
// handled by the same rule (a regular target is replaced, the link stays).

#include <string>

namespace vrths {

/// The bytes of the regular file at path. Throws ConfigError(key, path,
/// reason): "cannot open the file" (missing, unreadable), "is not a regular
/// file" (a directory would read as nothing, a FIFO would block), "cannot
/// read the file" (an error while reading). `key` names what the file is for
/// (the option that gave it: "config", "study", ...).
std::string readFile(const std::string& path, const std::string& key);

/// Where and how an output named `path` is written.
struct OutputTarget {
    /// The file written: `path` with its symbolic links followed (the link's
    /// directory holds a relative target), or `path` itself.
    std::string path;
    /// An existing file that is not a regular one: written in place, never
    /// replaced. False: absent or regular, replaced by path + ".part".
    bool writeThrough = false;
    /// >= 0: the name is this process's open descriptor (/dev/stdout,
    /// /dev/fd/N, /proc/self/fd/N), written through a duplicate of it so
    /// that its offset (a `>> log` redirection, the lines printed after)
    /// is shared.
    int descriptor = -1;

    /// What is opened and written: path + ".part", or path written through.
    std::string written() const { return writeThrough ? path : path + ".part"; }
};

/// The rule above for `path` (at most 40 links followed, else an error like
/// the system's ELOOP). Looks only: creates nothing. A path that cannot be
/// looked at (a missing directory) is left to the writer's open to report.
OutputTarget outputTargetOf(const std::string& path);

/// Opens target.written() for writing: the .part created or truncated
/// (0644), or the file written through opened as it is (never created nor
/// truncated). Throws std::runtime_error "cannot write FILE: reason".
int openOutput(const OutputTarget& target);

/// Ends a write of fd (from openOutput): a .part is synced, closed and
/// renamed over target.path; a file written through is closed. fd is closed
/// either way; throws std::runtime_error naming the file (the .part stays:
/// the caller decides whether it is worth keeping).
void finishOutput(int fd, const OutputTarget& target);

}  // namespace vrths
