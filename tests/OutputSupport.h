#pragma once
// Helpers of the tests of what the writers do to the path they are given
// (models/Files.h outputTargetOf): stat(2) of a path, device nodes of the
// test's own, a FIFO read on a thread.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

namespace vrths::test {

/// The bytes of the file at path ("" when it cannot be read).
inline std::string fileBytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

/// A fresh temporary directory (created).
inline std::string makeTempDir(const std::string& name) {
    const char* base = std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "/tmp";
    const std::string dir = std::string(base) + "/vrths_out_" + std::to_string(::getpid()) + "_" + name;
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

/// lstat(2) of path (a test failure when there is nothing).
inline struct stat lstatOf(const std::string& path) {
    struct stat st {};
    EXPECT_EQ(::lstat(path.c_str(), &st), 0) << path << ": " << std::strerror(errno);
    return st;
}

/// A character device node at path with major/minor (root only): false when
/// this process may not make one.
inline bool makeCharDevice(const std::string& path, unsigned major, unsigned minor) {
    return ::mknod(path.c_str(), S_IFCHR | 0666, makedev(major, minor)) == 0;
}

/// Reads a FIFO on a thread of its own (the writer blocks once the pipe is
/// full): opened before the writer opens it, read until the writer closes it
/// after writing, or 20 s at most.
class FifoReader {
public:
    explicit FifoReader(const std::string& path) : m_fd(::open(path.c_str(), O_RDONLY | O_NONBLOCK)) {
        EXPECT_GE(m_fd, 0) << path << ": " << std::strerror(errno);
        m_thread = std::thread([this] { run(); });
    }
    ~FifoReader() {
        if (m_thread.joinable()) m_thread.join();
        if (m_fd >= 0) ::close(m_fd);
    }
    /// What arrived (waits for the reader to end).
    std::string text() {
        if (m_thread.joinable()) m_thread.join();
        return m_text;
    }

private:
    void run() {
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
        char buf[65536];
        while (m_fd >= 0 && std::chrono::steady_clock::now() < deadline) {
            pollfd p{m_fd, POLLIN, 0};
            if (::poll(&p, 1, 100) <= 0) continue;
            const ssize_t n = ::read(m_fd, buf, sizeof buf);
            if (n > 0) {
                m_text.append(buf, size_t(n));
            } else if (n == 0) {
                if (!m_text.empty()) return;                                 // the writer wrote and closed
                std::this_thread::sleep_for(std::chrono::milliseconds(10));  // no writer yet
            } else if (errno != EAGAIN && errno != EINTR) {
                return;
            }
        }
    }
    int m_fd;
    std::string m_text;
    std::thread m_thread;
};

}  // namespace vrths::test
