#include "scene_location.h"

#include <algorithm>
#include <utility>

#include <nlohmann/json.hpp>

#include "scene_loader.h"

namespace rt {

namespace {

bool isPlainName(std::string_view key) {
    return !key.empty() && std::all_of(key.begin(), key.end(), [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
    });
}

}  // namespace

void appendKeyToPath(std::string& path, std::string_view key) {
    if (isPlainName(key)) {
        if (!path.empty()) path += '.';
        path += key;
    } else {
        path += '[' + nlohmann::json(std::string(key)).dump() + ']';
    }
}

Location Location::key(std::string_view key) const {
    std::string path = path_;
    appendKeyToPath(path, key);
    return Location(file_, std::move(path));
}

Location Location::index(std::size_t index) const {
    return Location(file_, path_ + '[' + std::to_string(index) + ']');
}

std::string displayPath(std::string_view path) {
    return path.empty() ? "top level" : std::string(path);
}

std::string Location::describe(std::string_view message) const {
    return *file_ + ": " + displayPath(path_) + ": " + std::string(message);
}

void Location::fail(std::string_view message) const {
    throw SceneError(describe(message));
}

void failAt(const std::string& file, std::string_view where, std::string_view message) {
    throw SceneError(file + ": " + std::string(where) + ": " + std::string(message));
}

}  // namespace rt
