// Every file a render writes must be a file of its own: not another output
// (--stats-json aimed at the image replaced it with JSON) and not an input
// (a scene named x.png rendered to itself). Checked before rendering, exit 2.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "input_file.h"

namespace rt {

// An output and how messages name it: {"out.png", "--output out.png"}.
struct NamedOutput {
    std::filesystem::path path;
    std::string shownAs;
};

// Refuses (InputError) two outputs that are one file, or an output that is
// one of the inputs. An existing file is the same as another when device and
// inode match (symlinks and hard links included); a new one when its
// folder's device and inode and its name match ("./a" and "a").
void refuseClashingOutputs(const std::vector<NamedOutput>& outputs, const std::vector<OpenedInput>& inputs);

}  // namespace rt
