#include "json_document.h"

#include <string>
#include <utility>
#include <vector>

#include "scene_location.h"
#include "text_position.h"

namespace rt {

namespace {

constexpr std::string_view kByteOrderMark = "\xEF\xBB\xBF";

// nlohmann-json's parse_error text is "[json.exception.parse_error.101] parse
// error at line L, column C: <detail>"; its line/column count bytes, so the
// position is recomputed here and only <detail> is kept.
std::string detailOf(const Json::exception& error) {
    const std::string_view what = error.what();
    const std::size_t column = what.find("column ");
    const std::size_t colon = what.find(": ", column == std::string_view::npos ? 0 : column);
    return std::string(colon == std::string_view::npos ? what : what.substr(colon + 2));
}

// SAX handler that builds the tree like nlohmann's own DOM parser, and also
// knows the JSON path being parsed, so duplicate keys and overflowing numbers
// can be reported where they are.
class DocumentBuilder {
public:
    DocumentBuilder(std::string_view text, const std::string& file) : text_(text), file_(file) {}

    Json takeResult() { return std::move(root_); }

    bool null() { return add(nullptr); }
    bool boolean(bool value) { return add(value); }
    bool number_integer(Json::number_integer_t value) { return add(value); }
    bool number_unsigned(Json::number_unsigned_t value) { return add(value); }
    bool number_float(Json::number_float_t value, const Json::string_t& /*literal*/) { return add(value); }
    bool string(Json::string_t& value) { return add(std::move(value)); }
    // Part of the SAX interface; JSON text has no binary values, so the lexer never calls it.
    bool binary(Json::binary_t& value) { return add(Json::binary(std::move(value))); }

    bool start_object(std::size_t /*elements*/) { return open(Json::object()); }
    bool start_array(std::size_t /*elements*/) { return open(Json::array()); }
    bool end_object() { return close(); }
    bool end_array() { return close(); }

    bool key(Json::string_t& key) {
        if (open_.back()->contains(key)) {
            failAt(file_, displayPath(pathOfContainer()),
                   "duplicate key " + Json(key).dump() + "; each key may appear only once in an object");
        }
        keys_.back() = std::move(key);
        return true;
    }

    bool parse_error(std::size_t position, const std::string& lastToken, const Json::exception& error) {
        // position counts the bytes read so far: for an overflow that is the
        // whole number token, otherwise it ends with the unexpected byte.
        constexpr int kNumberOverflow = 406;
        if (error.id == kNumberOverflow) {
            const std::size_t tokenStart = position - lastToken.size();
            failAt(file_, toString(positionOfByte(text_, tokenStart)),
                   "number " + lastToken + " (at " + pathOfValue() + ") overflows; expected a finite number");
        }
        failAt(file_, toString(positionOfByte(text_, position == 0 ? 0 : position - 1)), detailOf(error));
    }

private:
    Json* insert(Json value) {
        if (open_.empty()) {
            root_ = std::move(value);
            return &root_;
        }
        Json& parent = *open_.back();
        if (parent.is_array()) {
            parent.push_back(std::move(value));
            return &parent.back();
        }
        Json& slot = parent[keys_.back()];
        slot = std::move(value);
        return &slot;
    }
    bool add(Json value) {
        insert(std::move(value));
        return true;
    }
    // Pointers into the tree stay valid: a container only grows while it is the
    // innermost open one, and then nothing holds pointers into its children.
    bool open(Json container) {
        open_.push_back(insert(std::move(container)));
        keys_.emplace_back();
        return true;
    }
    bool close() {
        open_.pop_back();
        keys_.pop_back();
        return true;
    }

    // Path of the innermost open container (its children are not included).
    std::string pathOfContainer() const {
        std::string path;
        for (std::size_t i = 0; i + 1 < open_.size(); ++i) appendStep(path, i, open_[i]->size() - 1);
        return path;
    }
    // Path of the value being parsed now, which is not in the tree yet.
    std::string pathOfValue() const {
        std::string path = pathOfContainer();
        if (!open_.empty()) appendStep(path, open_.size() - 1, open_.back()->size());
        return displayPath(path);
    }
    void appendStep(std::string& path, std::size_t depth, std::size_t arrayIndex) const {
        if (open_[depth]->is_array()) {
            path += '[' + std::to_string(arrayIndex) + ']';
        } else {
            appendKeyToPath(path, keys_[depth]);
        }
    }

    std::string_view text_;
    const std::string& file_;
    Json root_;
    std::vector<Json*> open_;        // open containers, outermost first
    std::vector<std::string> keys_;  // keys_[i]: last key read in open_[i] (objects only)
};

}  // namespace

Json parseJsonDocument(std::string_view text, const std::string& file) {
    if (text.starts_with(kByteOrderMark)) text.remove_prefix(kByteOrderMark.size());
    if (const auto bad = findInvalidUtf8(text)) {
        failAt(file, toString(positionOfByte(text, *bad)), "not valid UTF-8; scene files must be UTF-8 text");
    }
    if (text.find_first_not_of(" \t\r\n") == std::string_view::npos) {
        failAt(file, toString(positionOfByte(text, text.size())), "file is empty or blank; expected a JSON object");
    }
    DocumentBuilder builder(text, file);
    Json::sax_parse(text.begin(), text.end(), &builder);
    return builder.takeResult();
}

}  // namespace rt
