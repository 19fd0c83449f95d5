#include "output_clash.h"

#include <optional>

#include <sys/stat.h>

#include "error.h"

namespace rt {
namespace {

struct FileId {
    dev_t device = 0;
    ino_t inode = 0;
    bool operator==(const FileId&) const = default;
};

std::optional<FileId> idOf(const std::filesystem::path& path) {
    struct stat info{};
    if (::stat(path.c_str(), &info) != 0) return std::nullopt;
    return FileId{info.st_dev, info.st_ino};
}

// Where a path writes: the file it names now (if any) and its entry, folder plus name.
struct OutputId {
    std::optional<FileId> file;
    std::optional<FileId> folder;
    std::string name;

    explicit OutputId(const std::filesystem::path& path)
        : file(idOf(path)),
          folder(idOf(path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path())),
          name(path.filename().string()) {}

    bool sameAs(const OutputId& other) const {
        if (file && other.file) return *file == *other.file;
        return folder && other.folder && *folder == *other.folder && name == other.name;
    }
};

}  // namespace

void refuseClashingOutputs(const std::vector<NamedOutput>& outputs, const std::vector<OpenedInput>& inputs) {
    std::vector<OutputId> ids;
    for (const NamedOutput& output : outputs) ids.emplace_back(output.path);
    for (std::size_t i = 0; i < outputs.size(); ++i) {
        for (std::size_t j = 0; j < i; ++j)
            if (ids[i].sameAs(ids[j]))
                throw InputError(outputs[i].shownAs + " is the same file as " + outputs[j].shownAs +
                                 "; every output needs a file of its own");
        if (!ids[i].file) continue;
        for (const OpenedInput& input : inputs)
            if (ids[i].file->device == input.device && ids[i].file->inode == input.inode)
                throw InputError(outputs[i].shownAs + " is the " + input.shownAs +
                                 "; an output must not replace an input");
    }
}

}  // namespace rt
