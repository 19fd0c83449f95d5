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

std::string quotedExcerpt(std::string_view text) {
    // Invalid UTF-8 (an OBJ name) is shown as U+FFFD rather than throwing.
    auto quote = [](std::string_view part) {
        return nlohmann::json(std::string(part)).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    };
    if (text.size() <= kExcerptBytes) return quote(text);
    std::size_t cut = kExcerptBytes - 8;
    while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;  // not inside a code point
    std::string shown = quote(text.substr(0, cut));
    shown.insert(shown.size() - 1, "...");
    return shown + " (" + std::to_string(text.size()) + " bytes)";
}

void appendKeyToPath(std::string& path, std::string_view key) {
    if (isPlainName(key) && key.size() <= kExcerptBytes) {
        if (!path.empty()) path += '.';
        path += key;
    } else {
        path += '[' + quotedExcerpt(key) + ']';
    }
}

std::string Location::path() const {
    if (parent_ == nullptr) return path_;
    std::string path = parent_->path();
    if (isIndex_) path += '[' + std::to_string(index_) + ']';
    else appendKeyToPath(path, key_);
    return path;
}

std::string displayPath(std::string_view path) {
    return path.empty() ? "top level" : std::string(path);
}

std::string Location::describe(std::string_view message) const {
    return *file_ + ": " + displayPath(path()) + ": " + std::string(message);
}

void Location::fail(std::string_view message) const {
    throw SceneError(describe(message));
}

void failAt(const std::string& file, std::string_view where, std::string_view message) {
    throw SceneError(file + ": " + std::string(where) + ": " + std::string(message));
}

}  // namespace rt
