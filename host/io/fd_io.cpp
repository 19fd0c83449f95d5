#include "fd_io.h"

#include <cerrno>
#include <cstdint>

#include <unistd.h>

namespace rt {

int writeFully(int fd, const void* data, std::size_t size) {
    auto bytes = static_cast<const std::uint8_t*>(data);
    while (size > 0) {
        ssize_t n = ::write(fd, bytes, size);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) return errno;
        if (n == 0) return EIO;
        bytes += n;
        size -= std::size_t(n);
    }
    return 0;
}

bool readFully(int fd, void* data, std::size_t size) {
    auto bytes = static_cast<std::uint8_t*>(data);
    while (size > 0) {
        ssize_t n = ::read(fd, bytes, size);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return false;
        bytes += n;
        size -= std::size_t(n);
    }
    return true;
}

}  // namespace rt
