// Files replaced all or none, with every system call checked: the bytes go to
// a temporary beside each target with write(), fsync() and close() checked,
// and only then are the temporaries renamed over the targets. A failure ends
// in FileError "PATH: <strerror text>" (PATH as the caller gave it), every
// target as it was and no temporary left.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "error.h"

namespace rt {

// A file that cannot be written: "PATH: <strerror text>".
class FileError : public FailureError {
public:
    using FailureError::FailureError;
};

struct FileBytes {
    std::filesystem::path path;
    std::vector<uint8_t> bytes;
};

// The temporary that `path` is staged in: ".STEM.<tag><pid>.ext" in the same
// directory (so the rename stays within one filesystem, and a glob for the
// extension still finds it when cleaning up by hand). Never longer than
// NAME_MAX: a stem too long for that is cut and ends in "~" and a hash.
std::filesystem::path stagingPath(const std::filesystem::path& path, const char* tag);

// ".STEM<suffix>" beside `path`, cut and hashed as stagingPath's is when too
// long: where stagingPath and the kept tiles of an interrupted render
// (kept_tiles.h) live.
std::filesystem::path hiddenSibling(const std::filesystem::path& path, const std::string& suffix);

// Refuses (InputError "PATH: reason"), before any work, a path that cannot be
// written: a directory, a missing or unwritable directory, an unwritable
// file, a name longer than its folder allows.
void checkWritablePath(const std::filesystem::path& path);

// Writes every file, all or none. With several files, each existing target
// is first hard-linked to a backup; if a later rename fails, the targets
// already replaced get their old contents back (or are removed if they did
// not exist) before the error is thrown. A directory that cannot hold hard
// links fails the write before anything is replaced.
void writeFilesAtomically(const std::vector<FileBytes>& files);

}  // namespace rt
