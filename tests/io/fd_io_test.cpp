// Whole buffers through write() and read(): writes cut short by signals still
// deliver every byte in order, a full disk and a closed reader are
// the errno of the failing call, and a file shorter than asked is a failed
// read, not a partial one taken as whole.
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdint>
#include <numeric>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <pthread.h>
#include <sys/time.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "fd_io.h"

namespace rt {
namespace {

std::vector<uint8_t> pattern(size_t size) {
    std::vector<uint8_t> bytes(size);
    std::iota(bytes.begin(), bytes.end(), uint8_t(7));
    return bytes;
}

std::atomic<int> interruptions{0};
void countInterruption(int) { interruptions.fetch_add(1); }

// A signal that lands while write() blocks on a full pipe ends that call with
// the bytes moved so far (a short count) or with EINTR when none moved: both
// must be taken up again where they stopped.
TEST(FdIo, WritesCutShortBySignalsStillDeliverEveryByteInOrder) {
    int ends[2];
    ASSERT_EQ(::pipe(ends), 0);
    struct sigaction count = {}, old = {};
    count.sa_handler = countInterruption;  // no SA_RESTART: the signal cuts the call short
    ASSERT_EQ(::sigaction(SIGALRM, &count, &old), 0);
    // The reader never takes SIGALRM (it inherits this mask), so the writer does.
    sigset_t alarm, previous;
    sigemptyset(&alarm);
    sigaddset(&alarm, SIGALRM);
    ASSERT_EQ(::pthread_sigmask(SIG_BLOCK, &alarm, &previous), 0);
    const std::vector<uint8_t> sent = pattern(8 << 20);  // 128 times a pipe's usual capacity
    std::vector<uint8_t> received;
    std::thread reader([&] {
        uint8_t piece[4096];
        for (ssize_t n; (n = ::read(ends[0], piece, sizeof piece)) > 0;) received.insert(received.end(), piece, piece + n);
    });
    ASSERT_EQ(::pthread_sigmask(SIG_SETMASK, &previous, nullptr), 0);
    itimerval every = {{0, 200}, {0, 200}}, stop = {};
    ASSERT_EQ(::setitimer(ITIMER_REAL, &every, nullptr), 0);
    const int error = writeFully(ends[1], sent.data(), sent.size());
    ::setitimer(ITIMER_REAL, &stop, nullptr);
    ::close(ends[1]);
    reader.join();
    ::close(ends[0]);
    ::sigaction(SIGALRM, &old, nullptr);
    EXPECT_EQ(error, 0);
    EXPECT_GT(interruptions.load(), 0);  // the signals did land during the write
    EXPECT_TRUE(received == sent) << received.size() << " of " << sent.size() << " bytes";
}

TEST(FdIo, AFullDiskIsItsErrno) {
    int fd = ::open("/dev/full", O_WRONLY | O_CLOEXEC);
    ASSERT_GE(fd, 0) << "Linux's /dev/full";
    const std::vector<uint8_t> bytes = pattern(10);
    EXPECT_EQ(writeFully(fd, bytes.data(), bytes.size()), ENOSPC);
    ::close(fd);
}

TEST(FdIo, AClosedReaderIsEpipe) {
    int ends[2];
    ASSERT_EQ(::pipe(ends), 0);
    ::close(ends[0]);
    struct sigaction ignore = {}, old = {};
    ignore.sa_handler = SIG_IGN;
    ASSERT_EQ(::sigaction(SIGPIPE, &ignore, &old), 0);
    const std::vector<uint8_t> bytes = pattern(10);
    EXPECT_EQ(writeFully(ends[1], bytes.data(), bytes.size()), EPIPE);
    ::sigaction(SIGPIPE, &old, nullptr);
    ::close(ends[1]);
}

TEST(FdIo, AFileShorterThanAskedIsAFailedRead) {
    int ends[2];
    ASSERT_EQ(::pipe(ends), 0);
    const std::vector<uint8_t> sent = pattern(100);
    ASSERT_EQ(writeFully(ends[1], sent.data(), sent.size()), 0);
    ::close(ends[1]);
    std::vector<uint8_t> first(60), rest(60);
    EXPECT_TRUE(readFully(ends[0], first.data(), first.size()));
    EXPECT_EQ(first, std::vector<uint8_t>(sent.begin(), sent.begin() + 60));
    EXPECT_FALSE(readFully(ends[0], rest.data(), rest.size()));  // 40 left, then the end
    ::close(ends[0]);
}

TEST(FdIo, ABadDescriptorFailsBothWays) {
    uint8_t byte = 0;
    EXPECT_EQ(writeFully(-1, &byte, 1), EBADF);
    EXPECT_FALSE(readFully(-1, &byte, 1));
}

}  // namespace
}  // namespace rt
