// The one rule of every writer of a file a user named (models/Files.h
// outputTargetOf): a regular file (or a new one) is replaced through
// PATH.part; a device, a FIFO or a descriptor's name (/dev/stdout) is
// written through, never replaced; a symbolic link stays a link and its
// target gets the content. Checked on writeFileAtomically and CsvStream
// against what stat(2) says of the path afterwards and the bytes a reader
// got. The device nodes are this test's own (mknod in a temporary
// directory, root only): a writer that still renamed would replace them, not
// /dev/null.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "OutputSupport.h"
#include "models/Files.h"
#include "models/TimeSeries.h"

using namespace vrths;
using namespace vrths::test;
namespace fs = std::filesystem;

TEST(OutputFiles, ARegularFileIsReplacedWholeThroughItsPart) {
    const std::string dir = makeTempDir("regular");
    const std::string path = dir + "/a.json";
    std::ofstream(path) << "old contents, longer than the new\n";
    const OutputTarget t = outputTargetOf(path);
    EXPECT_FALSE(t.writeThrough);
    EXPECT_EQ(t.written(), path + ".part");
    writeFileAtomically(path, "new\n");
    EXPECT_EQ(fileBytes(path), "new\n");
    EXPECT_TRUE(S_ISREG(lstatOf(path).st_mode));
    EXPECT_FALSE(fs::exists(path + ".part"));
    fs::remove_all(dir);
}

TEST(OutputFiles, AFifoIsWrittenThroughAndStaysAFifo) {
    const std::string dir = makeTempDir("fifo");
    const std::string fifo = dir + "/out.json";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0) << std::strerror(errno);
    // More than a pipe holds (64 KiB): the writer needs the reader reading beside it.
    const std::string text = std::string(200000, 'x') + "\n";
    {
        FifoReader reader(fifo);
        writeFileAtomically(fifo, text);
        EXPECT_EQ(reader.text(), text);
    }
    EXPECT_TRUE(S_ISFIFO(lstatOf(fifo).st_mode));
    EXPECT_FALSE(fs::exists(dir + "/out.json.part"));

    // The CSV stream of a run's rows too: no .part, the rows through the FIFO.
    const std::string csv = dir + "/timeseries.csv";
    ASSERT_EQ(::mkfifo(csv.c_str(), 0644), 0) << std::strerror(errno);
    {
        FifoReader reader(csv);
        {
            CsvStream s(csv);
            s.header({"t", "x"});
            for (int k = 0; k < 3; ++k) s.row({double(k), 0.5 * k});
            s.commit();
        }
        EXPECT_EQ(reader.text(), "t,x\n0,0\n1,0.5\n2,1\n");
    }
    EXPECT_TRUE(S_ISFIFO(lstatOf(csv).st_mode));
    EXPECT_FALSE(fs::exists(csv + ".part"));
    fs::remove_all(dir);
}

TEST(OutputFiles, ASymbolicLinkStaysALinkAndItsTargetGetsTheContent) {
    const std::string dir = makeTempDir("link");
    fs::create_directories(dir + "/data");
    std::ofstream(dir + "/data/target.json") << "old\n";
    const std::string link = dir + "/out.json";
    fs::create_symlink("data/target.json", link);  // relative: from the link's directory
    writeFileAtomically(link, "new\n");
    EXPECT_TRUE(S_ISLNK(lstatOf(link).st_mode));
    EXPECT_EQ(fs::read_symlink(link), fs::path("data/target.json"));
    EXPECT_EQ(fileBytes(dir + "/data/target.json"), "new\n");
    EXPECT_TRUE(S_ISREG(lstatOf(dir + "/data/target.json").st_mode));
    EXPECT_FALSE(fs::exists(link + ".part"));
    EXPECT_FALSE(fs::exists(dir + "/data/target.json.part"));

    // A link to a link, and one whose target does not exist yet (made through it).
    const std::string chain = dir + "/chain.json";
    fs::create_symlink(link, chain);
    writeFileAtomically(chain, "chained\n");
    EXPECT_TRUE(S_ISLNK(lstatOf(chain).st_mode));
    EXPECT_TRUE(S_ISLNK(lstatOf(link).st_mode));
    EXPECT_EQ(fileBytes(dir + "/data/target.json"), "chained\n");
    const std::string dangling = dir + "/new.csv";
    fs::create_symlink(dir + "/data/new.csv", dangling);
    {
        CsvStream s(dangling);
        s.header({"t"});
        s.row({1.0});
        s.commit();
    }
    EXPECT_TRUE(S_ISLNK(lstatOf(dangling).st_mode));
    EXPECT_EQ(fileBytes(dir + "/data/new.csv"), "t\n1\n");

    // A loop of links is an error naming the path, nothing written.
    fs::create_symlink(dir + "/loop_b", dir + "/loop_a");
    fs::create_symlink(dir + "/loop_a", dir + "/loop_b");
    try {
        writeFileAtomically(dir + "/loop_a", "x\n");
        ADD_FAILURE() << "a loop of links was written";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find(dir + "/loop_a"), std::string::npos) << e.what();
    }
    EXPECT_TRUE(S_ISLNK(lstatOf(dir + "/loop_a").st_mode));
    fs::remove_all(dir);
}

TEST(OutputFiles, ADeviceNodeIsWrittenThroughAndStaysADevice) {
    const std::string dir = makeTempDir("device");
    const std::string null = dir + "/null";
    if (!makeCharDevice(null, 1, 3))
        GTEST_SKIP() << "cannot make a device node here: " << std::strerror(errno);
    writeFileAtomically(null, "discarded\n");
    struct stat st = lstatOf(null);
    EXPECT_TRUE(S_ISCHR(st.st_mode));
    EXPECT_EQ(major(st.st_rdev), 1u);
    EXPECT_EQ(minor(st.st_rdev), 3u);
    EXPECT_FALSE(fs::exists(null + ".part"));
    {
        CsvStream s(null);
        s.header({"t"});
        for (int k = 0; k < 50000; ++k) s.row({double(k)});
        s.commit();
    }
    st = lstatOf(null);
    EXPECT_TRUE(S_ISCHR(st.st_mode));
    EXPECT_EQ(minor(st.st_rdev), 3u);
    EXPECT_FALSE(fs::exists(null + ".part"));
    // A link to the device: the link and the device both stay.
    fs::create_symlink(null, dir + "/link");
    writeFileAtomically(dir + "/link", "discarded\n");
    EXPECT_TRUE(S_ISLNK(lstatOf(dir + "/link").st_mode));
    EXPECT_TRUE(S_ISCHR(lstatOf(null).st_mode));
    fs::remove_all(dir);
}

TEST(OutputFiles, AWriteTheDeviceRefusesIsAnErrorNamingIt) {
    const std::string dir = makeTempDir("full");
    const std::string full = dir + "/full";  // /dev/full's numbers: every write fails with ENOSPC
    if (!makeCharDevice(full, 1, 7))
        GTEST_SKIP() << "cannot make a device node here: " << std::strerror(errno);
    try {
        writeFileAtomically(full, "{}\n");
        ADD_FAILURE() << "a write to a full device succeeded";
    } catch (const std::runtime_error& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find(full), std::string::npos) << what;
        EXPECT_NE(what.find(std::strerror(ENOSPC)), std::string::npos) << what;
        EXPECT_EQ(what.find(".part"), std::string::npos) << what;
    }
    EXPECT_TRUE(S_ISCHR(lstatOf(full).st_mode));
    EXPECT_FALSE(fs::exists(full + ".part"));
    // The stream fails at the latest when it commits, and never renames.
    bool threw = false;
    try {
        CsvStream s(full);
        s.header({"t"});
        s.row({1.0});
        s.commit();
    } catch (const std::runtime_error& e) {
        threw = true;
        EXPECT_NE(std::string(e.what()).find(full), std::string::npos) << e.what();
    }
    EXPECT_TRUE(threw);
    EXPECT_TRUE(S_ISCHR(lstatOf(full).st_mode));
    fs::remove_all(dir);
}

TEST(OutputFiles, ADescriptorsNameIsWrittenThroughTheDescriptor) {
    // /dev/stdout redirected to a file (`> out` or `>> log`): the text goes
    // where the descriptor is, between what was written before and after.
    const std::string dir = makeTempDir("descriptor");
    const std::string file = dir + "/log";
    const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::write(fd, "before\n", 7), 7);
    for (const std::string name : {"/proc/self/fd/", "/dev/fd/"}) {
        const OutputTarget t = outputTargetOf(name + std::to_string(fd));
        EXPECT_TRUE(t.writeThrough) << name;
        EXPECT_EQ(t.descriptor, fd) << name;
        writeFileAtomically(name + std::to_string(fd), "json\n");
    }
    ASSERT_EQ(::write(fd, "after\n", 6), 6);
    ::close(fd);
    EXPECT_EQ(fileBytes(file), "before\njson\njson\nafter\n");
    EXPECT_TRUE(S_ISREG(lstatOf(file).st_mode));
    fs::remove_all(dir);
}
