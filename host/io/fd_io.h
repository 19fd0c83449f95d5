// A whole buffer through write() or read(), whatever the kernel takes or
// gives per call: a short count is not an error, only the call that fails is.
#pragma once

#include <cstddef>

namespace rt {

// write() until all `size` bytes are written, retrying on EINTR. Returns 0,
// or the errno of the call that failed (EIO for a call that wrote nothing).
int writeFully(int fd, const void* data, std::size_t size);

// read() until `size` bytes are read, retrying on EINTR: false at the end of
// the file before that, or on an error.
bool readFully(int fd, void* data, std::size_t size);

}  // namespace rt
