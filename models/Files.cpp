#include "Files.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "Config.h"

namespace vrths {

std::string readFile(const std::string& path, const std::string& key) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) throw ConfigError(key, path, "cannot open the file");
    if (!std::filesystem::is_regular_file(path, ec)) throw ConfigError(key, path, "is not a regular file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw ConfigError(key, path, "cannot open the file");
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw ConfigError(key, path, "cannot read the file");
    return text.str();
}

namespace {

constexpr int kMaxLinks = 40;  // as Linux's path resolution (ELOOP beyond)

/// The directory holding `path`'s last component, its links resolved ("" if it cannot be).
std::string realDirectoryOf(const std::string& path) {
    const std::string::size_type slash = path.find_last_of('/');
    const std::string dir = slash == std::string::npos ? "." : slash == 0 ? "/" : path.substr(0, slash);
    char buf[PATH_MAX];
    return ::realpath(dir.c_str(), buf) ? std::string(buf) : std::string();
}

/// N when dir/name is this process's descriptor N (dir: /proc/<our pid>/fd), else -1.
int ownDescriptor(const std::string& dir, const std::string& name) {
    if (dir != "/proc/" + std::to_string(::getpid()) + "/fd" || name.empty() || name.size() > 9) return -1;
    for (char c : name)
        if (c < '0' || c > '9') return -1;
    return std::atoi(name.c_str());
}

}  // namespace

OutputTarget outputTargetOf(const std::string& path) {
    OutputTarget t;
    t.path = path;
    for (int links = 0;; ++links) {
        struct stat st {};
        if (::lstat(t.path.c_str(), &st) != 0) return t;  // absent: created (a link's target too)
        if (S_ISREG(st.st_mode)) return t;
        if (!S_ISLNK(st.st_mode)) {
            t.writeThrough = true;
            return t;
        }
        if (links == kMaxLinks)
            throw std::runtime_error("cannot write " + path + ": " + std::strerror(ELOOP));
        const std::string dir = realDirectoryOf(t.path);
        const std::string::size_type slash = t.path.find_last_of('/');
        const std::string name = slash == std::string::npos ? t.path : t.path.substr(slash + 1);
        // /proc's descriptor links name an open file, not a path: replacing
        // what they point to would detach it from the descriptor.
        if (const int fd = ownDescriptor(dir, name); fd >= 0) {
            t.writeThrough = true;
            t.descriptor = fd;
            return t;
        }
        char buf[PATH_MAX];
        const ssize_t n = ::readlink(t.path.c_str(), buf, sizeof buf - 1);
        if (n < 0) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
        const std::string target(buf, size_t(n));
        if (dir.rfind("/proc/", 0) == 0) {  // another process's descriptor: opened as it is
            t.writeThrough = true;
            return t;
        }
        t.path = target[0] == '/' ? target : (dir == "/" ? "" : dir) + "/" + target;
    }
}

int openOutput(const OutputTarget& target) {
    int fd = -1;
    if (target.descriptor >= 0) {
        std::fflush(nullptr);  // what was printed before goes first
        fd = ::fcntl(target.descriptor, F_DUPFD_CLOEXEC, 0);
    } else if (target.writeThrough) {
        fd = ::open(target.path.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
    } else {
        fd = ::open(target.written().c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    }
    if (fd < 0) throw std::runtime_error("cannot write " + target.written() + ": " + std::strerror(errno));
    return fd;
}

void finishOutput(int fd, const OutputTarget& target) {
    if (target.writeThrough) {
        if (::close(fd) != 0 && errno != EINTR)
            throw std::runtime_error("error while writing " + target.path + ": " + std::strerror(errno));
        return;
    }
    const std::string part = target.written();
    const bool synced = ::fsync(fd) == 0 || errno == EINVAL;  // EINVAL: a file system without fsync
    const int syncError = errno;
    const bool closed = ::close(fd) == 0;
    if (!synced || !closed)
        throw std::runtime_error("error while writing " + part + ": " +
                                 std::strerror(synced ? errno : syncError));
    if (std::rename(part.c_str(), target.path.c_str()) != 0)
        throw std::runtime_error("cannot rename " + part + " to " + target.path + ": " +
                                 std::strerror(errno));
}

}  // namespace vrths
