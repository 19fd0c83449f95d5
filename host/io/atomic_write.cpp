#include "atomic_write.h"

#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>
#include <system_error>

#include <fcntl.h>
#include <unistd.h>

#include "fd_io.h"
#include "file_extension.h"
#include "temp_files.h"

namespace rt {
namespace {

[[noreturn]] void throwErrno(const std::filesystem::path& path, int error) {
    throw FileError(path.string() + ": " + std::strerror(error));
}

// The file's bytes on disk, synced, so that a crash after the rename cannot
// leave the name pointing at unwritten blocks. Returns 0 or an errno value.
int writeSynced(const std::filesystem::path& path, const std::vector<uint8_t>& bytes) {
    ::unlink(path.c_str());  // a stale temporary of a dead process with the same pid
    int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0) return errno;
    int error = writeFully(fd, bytes.data(), bytes.size());
    if (!error && ::fsync(fd) != 0) error = errno;
    if (::close(fd) != 0 && !error) error = errno;
    return error;
}

bool isDirectory(const std::filesystem::path& path) {
    std::error_code ec;
    return std::filesystem::is_directory(path, ec);
}

struct Staged {
    std::filesystem::path temp, backup;
    bool backedUp = false;  // the old target is linked at `backup`
    bool placed = false;    // `temp` is renamed over the target
};

}  // namespace

std::filesystem::path hiddenSibling(const std::filesystem::path& path, const std::string& suffix) {
    std::filesystem::path dir = path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
    std::string stem = path.stem().string();
    // A legal name of up to NAME_MAX bytes must still have a sibling that fits:
    // a long stem keeps its start and a hash of the whole (two long names of one
    // render, image and AOV sidecar, differ in it).
    if (1 + stem.size() + suffix.size() > NAME_MAX) {
        char hash[20];
        std::snprintf(hash, sizeof hash, "~%016zx", std::hash<std::string>{}(stem));
        const std::size_t keep = NAME_MAX - 1 - suffix.size() - std::strlen(hash);
        stem = stem.substr(0, keep) + hash;
    }
    std::string name = ".";
    name += stem;
    name += suffix;
    return dir / name;
}

std::filesystem::path stagingPath(const std::filesystem::path& path, const char* tag) {
    // Appends rather than operator+ chains, which trip GCC 12's false -Wrestrict (GCC bug 105329).
    std::string suffix = ".";
    suffix += tag;
    suffix += std::to_string(::getpid());
    suffix += lowerExtension(path);
    return hiddenSibling(path, suffix);
}

void checkWritablePath(const std::filesystem::path& path) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (path.empty()) throw InputError("no output path given");
    const std::string name = path.string();
    if (fs::is_directory(path, ec)) throw InputError(name + ": is a directory, expected a file name");
    fs::path dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
    if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
        throw InputError(name + ": directory " + dir.string() + " is a file, not a directory");
    if (!fs::is_directory(dir, ec)) throw InputError(name + ": directory " + dir.string() + " does not exist");
    if (::access(dir.c_str(), W_OK) != 0) throw InputError(name + ": directory " + dir.string() + " is not writable");
    if (fs::exists(path, ec) && ::access(path.c_str(), W_OK) != 0)
        throw InputError(name + ": existing file is not writable");
    const long nameMax = ::pathconf(dir.c_str(), _PC_NAME_MAX);
    const std::size_t nameBytes = path.filename().string().size();
    if (nameMax > 0 && nameBytes > std::size_t(nameMax))
        throw InputError(name + ": file name of " + std::to_string(nameBytes) + " bytes is longer than the " +
                         std::to_string(nameMax) + " its folder allows");
}

void writeFilesAtomically(const std::vector<FileBytes>& files) {
    std::vector<Staged> staged(files.size());
    // What a second stop signal unlinks (temp_files.h). Backups are not
    // listed: they hold the only copy of a target already replaced.
    std::vector<TempFileRegistration> registered;
    registered.reserve(files.size());
    auto undo = [&] {
        for (size_t i = 0; i < files.size(); ++i) {
            Staged& s = staged[i];
            if (s.placed) {
                if (s.backedUp) ::rename(s.backup.c_str(), files[i].path.c_str());
                else ::unlink(files[i].path.c_str());
            } else if (!s.temp.empty()) {
                ::unlink(s.temp.c_str());
            }
            if (s.backedUp && !s.placed) ::unlink(s.backup.c_str());
        }
    };
    for (size_t i = 0; i < files.size(); ++i) {
        staged[i].temp = stagingPath(files[i].path, "tmp");
        registered.emplace_back(staged[i].temp.c_str());
        if (int error = writeSynced(staged[i].temp, files[i].bytes)) {
            undo();
            throwErrno(files[i].path, error);
        }
    }
    // From here on the targets change: a second stop signal waits (temp_files.h).
    const CommitSection commit;
    if (files.size() > 1)
        for (size_t i = 0; i < files.size(); ++i) {
            Staged& s = staged[i];
            s.backup = stagingPath(files[i].path, "old");
            ::unlink(s.backup.c_str());
            if (::link(files[i].path.c_str(), s.backup.c_str()) == 0) {
                s.backedUp = true;
            } else if (errno != ENOENT && !(errno == EPERM && isDirectory(files[i].path))) {
                // (A target that became a directory since the checks cannot be
                // linked, but needs no backup: the rename reports EISDIR.)
                int error = errno;
                undo();
                throwErrno(files[i].path, error);
            }
        }
    for (size_t i = 0; i < files.size(); ++i) {
        if (::rename(staged[i].temp.c_str(), files[i].path.c_str()) != 0) {
            int error = errno;
            undo();
            throwErrno(files[i].path, error);
        }
        staged[i].placed = true;
    }
    for (const Staged& s : staged)
        if (s.backedUp) ::unlink(s.backup.c_str());
}

}  // namespace rt
