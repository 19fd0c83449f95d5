// File names' extensions, which choose formats in any case.
#pragma once

#include <filesystem>
#include <string>

namespace rt {

// ".png" for "out.PNG".
std::string lowerExtension(const std::filesystem::path& path);

}  // namespace rt
