#include "json_document.h"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include <simdjson.h>

#include "json_number.h"
#include "scene_location.h"
#include "text_position.h"

namespace rt {

namespace {

namespace od = simdjson::ondemand;

static_assert(kJsonReadPadding >= simdjson::SIMDJSON_PADDING);

constexpr std::string_view kByteOrderMark = "\xEF\xBB\xBF";

// Stage 1 finds a bad string without saying where; this scan does: the first
// control character inside a string, else the opening quote of a string that
// never closes.
std::size_t locateStringProblem(std::string_view text) {
    bool inString = false;
    std::size_t opening = 0;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const auto byte = static_cast<unsigned char>(text[i]);
        if (!inString) {
            if (byte == '"') inString = true, opening = i;
        } else if (byte < 0x20) {
            return i;
        } else if (byte == '\\') {
            if (i + 1 < text.size() && static_cast<unsigned char>(text[i + 1]) >= 0x20) ++i;
        } else if (byte == '"') {
            inString = false;
        }
    }
    return inString ? opening : text.size();
}

std::string_view trimTrailingSpace(std::string_view token) {
    while (!token.empty() && (token.back() == ' ' || token.back() == '\t' || token.back() == '\n' ||
                              token.back() == '\r'))
        token.remove_suffix(1);
    return token;
}

constexpr std::size_t kReservedMembers = 4;

// Walks the On-Demand document depth-first, in file order, building the tree.
class TreeBuilder {
public:
    TreeBuilder(std::string_view text, const std::string& file, od::document& document, const ArrayStream* stream)
        : text_(text), file_(file), document_(document), stream_(stream) {}

    Json root() {
        Json tree = value(document_, true);
        // Past the root value the document has no more tokens, unless something follows it.
        const char* after = nullptr;
        if (document_.current_location().get(after) == simdjson::SUCCESS) {
            syntaxError("unexpected " + describeNextByte() + "; expected end of input");
        }
        return tree;
    }

private:
    struct Step {
        std::string_view key;  // valid for the whole parse: it points into the parser's string buffer
        std::size_t index = 0;
        bool isIndex = false;
    };

    template <class Value>
    Json value(Value& v, bool topLevel = false) {
        od::json_type type{};
        check(v.type().get(type));
        switch (type) {
            case od::json_type::object: {
                enterNested();
                od::object object;
                check(v.get_object().get(object));
                return this->object(object, topLevel);
            }
            case od::json_type::array: {
                enterNested();
                od::array array;
                check(v.get_array().get(array));
                return this->array(array);
            }
            case od::json_type::number:
                return number(v);
            case od::json_type::string: {
                std::string_view text;
                check(v.get_string().get(text));
                return Json(std::string(text));
            }
            case od::json_type::boolean: {
                bool flag = false;
                check(v.get_bool().get(flag));
                return Json(flag);
            }
            case od::json_type::null: {
                bool isNull = false;
                if (v.is_null().get(isNull) || !isNull) check(simdjson::N_ATOM_ERROR);
                return Json(nullptr);
            }
        }
        check(simdjson::TAPE_ERROR);
        return Json();  // unreachable: check throws
    }

    Json object(od::object& object, bool topLevel) {
        // Reserved so that a scene object's few keys cost one allocation, not three.
        Json result = Json::object();
        Json::object_t& members = result.get_ref<Json::object_t&>();
        members.reserve(kReservedMembers);
        path_.push_back({});
        for (auto member : object) {
            od::field field;
            check(std::move(member).get(field));
            std::string_view key;
            check(field.unescaped_key().get(key));
            std::string name(key);
            if (result.contains(name)) {
                path_.pop_back();
                failAt(file_, displayPath(pathText()),
                       "duplicate key " + quotedExcerpt(name) + "; each key may appear only once in an object");
            }
            path_.back().key = key;
            od::value child = field.value();
            if (topLevel && stream_ && key == stream_->key && streamArray(child, result)) {
                members.emplace_back(std::move(name), Json::array());
            } else {
                members.emplace_back(std::move(name), value(child));
            }
        }
        path_.pop_back();
        return result;
    }

    Json array(od::array& array) {
        Json result = Json::array();
        result.get_ref<Json::array_t&>().reserve(kReservedMembers);
        path_.push_back({{}, 0, true});
        for (auto element : array) {
            od::value child;
            check(std::move(element).get(child));
            result.push_back(value(child));
            ++path_.back().index;
        }
        path_.pop_back();
        return result;
    }

    // Hands each element of `v` to the stream if it is an array the stream takes.
    bool streamArray(od::value& v, const Json& topLevelSoFar) {
        od::json_type type{};
        check(v.type().get(type));
        if (type != od::json_type::array || !stream_->begin(topLevelSoFar)) return false;
        od::array array;
        check(v.get_array().get(array));
        path_.push_back({{}, 0, true});
        for (auto element : array) {
            od::value child;
            check(std::move(element).get(child));
            // An element the stream reads from its text is left unread here: the array skips it.
            const char* first = child.raw_json_token().data();
            const std::string_view rest(first, std::size_t(text_.data() + text_.size() - first));
            if (!stream_->text || !stream_->text(rest, path_.back().index)) {
                stream_->element(value(child), path_.back().index);
            }
            ++path_.back().index;
        }
        path_.pop_back();
        return true;
    }

    // Every number is read from its own text (json_number.h), never from
    // simdjson's get_number, which reads more than 19 significant digits as 0.
    // One beyond a double's range is an error at its first byte, as is a
    // nonzero number that underflows to 0.
    template <class Value>
    Json number(Value& v) {
        std::string_view token;
        if constexpr (std::is_same_v<Value, od::value>) {
            token = v.raw_json_token();
        } else {
            check(v.raw_json_token().get(token));
        }
        token = trimTrailingSpace(token);
        if (!isJsonNumber(token)) check(simdjson::NUMBER_ERROR);
        const std::optional<JsonNumber> number = readJsonNumber(token);
        if (!number) {
            const bool overflows = std::abs(std::strtod(std::string(token).c_str(), nullptr)) == HUGE_VAL;
            failAt(file_, toString(positionOfByte(text_, std::size_t(token.data() - text_.data()))),
                   "number " + std::string(token.substr(0, kExcerptBytes)) + (token.size() > kExcerptBytes ? "..." : "") + " (at " + displayPath(pathText()) + ") " +
                       (overflows ? "overflows; expected a finite number" : "underflows to 0; write 0 or a larger magnitude"));
        }
        return std::visit([](auto value) { return Json(value); }, *number);
    }

    // Nesting deeper than kMaxJsonNesting is refused before descending, so the
    // builder's recursion is bounded by a constant, never by the input.
    void enterNested() {
        if (path_.size() >= kMaxJsonNesting) {
            failAt(file_, toString(positionOfByte(text_, offsetNow())),
                   "arrays and objects nest deeper than " + std::to_string(kMaxJsonNesting) + " levels (at " +
                       displayPath(pathText()) + ")");
        }
    }

    std::string pathText() const {
        std::string path;
        for (const Step& step : path_) {
            if (step.isIndex) {
                path += '[' + std::to_string(step.index) + ']';
            } else {
                appendKeyToPath(path, step.key);
            }
        }
        return path;
    }

    std::size_t offsetNow() {
        const char* at = nullptr;
        if (document_.current_location().get(at) != simdjson::SUCCESS) return text_.size();
        return std::min(text_.size(), std::size_t(at - text_.data()));
    }

    std::string describeNextByte() {
        const std::size_t offset = offsetNow();
        if (offset >= text_.size()) return "end of input";
        const auto byte = static_cast<unsigned char>(text_[offset]);
        if (byte > 0x20 && byte < 0x7F) return std::string("'") + char(byte) + "'";
        static const char* const kHex = "0123456789ABCDEF";
        return std::string("byte 0x") + kHex[byte >> 4] + kHex[byte & 15];
    }

    [[noreturn]] void syntaxError(const std::string& message) {
        failAt(file_, toString(positionOfByte(text_, offsetNow())), "syntax error: " + message);
    }

    void check(simdjson::error_code error) {
        switch (error) {
            case simdjson::SUCCESS:
                return;
            case simdjson::T_ATOM_ERROR:
            case simdjson::F_ATOM_ERROR:
            case simdjson::N_ATOM_ERROR:
                syntaxError("invalid literal; expected true, false, null, a number, a string, an array or an object");
            case simdjson::NUMBER_ERROR:
                syntaxError("invalid number");
            case simdjson::STRING_ERROR:
                syntaxError("invalid string escape");
            case simdjson::DEPTH_ERROR:
                syntaxError("arrays and objects nest too deeply");
            case simdjson::INCOMPLETE_ARRAY_OR_OBJECT:
                failAt(file_, toString(positionOfByte(text_, text_.size())),
                       "syntax error: unexpected end of input; an array or object is not closed");
            case simdjson::MEMALLOC:
                throw std::bad_alloc();
            default:
                syntaxError("unexpected " + describeNextByte());
        }
    }

    std::string_view text_;
    const std::string& file_;
    od::document& document_;
    const ArrayStream* stream_;
    std::vector<Step> path_;  // where the value being read sits
};

// Stage 1 (structure and UTF-8) failed: say where, with a scan of our own.
[[noreturn]] void failStageOne(simdjson::error_code error, std::string_view text, const std::string& file) {
    if (error == simdjson::MEMALLOC) throw std::bad_alloc();
    if (error == simdjson::UTF8_ERROR) {
        const std::size_t bad = findInvalidUtf8(text).value_or(text.size());
        failAt(file, toString(positionOfByte(text, bad)), "not valid UTF-8; scene files must be UTF-8 text");
    }
    if (error == simdjson::UNESCAPED_CHARS || error == simdjson::UNCLOSED_STRING) {
        const std::size_t at = locateStringProblem(text);
        failAt(file, toString(positionOfByte(text, at)),
               at < text.size() && text[at] != '"' ? "syntax error: control character in a string; write it escaped"
                                                   : "syntax error: string is never closed");
    }
    failAt(file, "1:1", std::string("cannot parse: ") + simdjson::error_message(error));
}

}  // namespace

Json parseJsonDocument(std::string_view text, std::size_t capacity, const std::string& file,
                       const ArrayStream* stream) {
    if (text.starts_with(kByteOrderMark)) {
        text.remove_prefix(kByteOrderMark.size());
        capacity -= kByteOrderMark.size();
    }
    if (text.find_first_not_of(" \t\r\n") == std::string_view::npos) {
        failAt(file, toString(positionOfByte(text, text.size())), "file is empty or blank; expected a JSON object");
    }
    std::optional<simdjson::padded_string> copy;
    if (capacity < text.size() + simdjson::SIMDJSON_PADDING) {
        copy.emplace(text);
        text = std::string_view(copy->data(), copy->size());
        capacity = text.size() + simdjson::SIMDJSON_PADDING;
    }
    od::parser parser;
    od::document document;
    if (const auto error = parser.iterate(text.data(), text.size(), capacity).get(document)) {
        failStageOne(error, text, file);
    }
    TreeBuilder builder(text, file, document, stream);
    return builder.root();
}

}  // namespace rt
