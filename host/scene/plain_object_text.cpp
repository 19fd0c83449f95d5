#include "plain_object_text.h"

#include <cstdint>

#include "json_number.h"
#include "json_reader.h"

namespace rt {

namespace {

// The keys of the three kinds, one bit each, so a duplicate is one test.
enum Key : std::uint32_t {
    kType = 1, kCenter = 2, kRadius = 4, kMaterial = 8, kVertices = 16, kBase = 32, kTop = 64, kCaps = 128
};

// The allowed keys of each kind, as parse_objects.cpp's ObjectReaders declare them.
constexpr std::uint32_t kSphereKeys = kType | kCenter | kRadius | kMaterial;
constexpr std::uint32_t kTriangleKeys = kType | kVertices | kMaterial;
constexpr std::uint32_t kCylinderKeys = kType | kBase | kTop | kRadius | kMaterial | kCaps;

std::optional<Key> keyOf(std::string_view name) {
    if (name == "type") return kType;
    if (name == "center") return kCenter;
    if (name == "radius") return kRadius;
    if (name == "material") return kMaterial;
    if (name == "vertices") return kVertices;
    if (name == "base") return kBase;
    if (name == "top") return kTop;
    if (name == "caps") return kCaps;
    return std::nullopt;
}

// A bounded forward scan; every read checks the end, and any surprise makes
// the whole entry irregular (ok = false), never an error.
class Cursor {
public:
    explicit Cursor(std::string_view text) : at_(text.data()), begin_(text.data()), end_(text.data() + text.size()) {}

    bool ok = true;
    std::size_t offset() const { return std::size_t(at_ - begin_); }

    void skipSpace() {
        while (at_ < end_ && (*at_ == ' ' || *at_ == '\n' || *at_ == '\r' || *at_ == '\t')) ++at_;
    }
    // The next non-space byte, consumed when it is `c`.
    bool take(char c) {
        skipSpace();
        if (at_ < end_ && *at_ == c) return ++at_, true;
        return false;
    }
    void expect(char c) {
        if (!take(c)) ok = false;
    }
    // A string without escapes or control characters (stage 1 checked its UTF-8).
    std::string_view plainString() {
        expect('"');
        const char* start = at_;
        while (ok && at_ < end_ && *at_ != '"') {
            if (*at_ == '\\' || static_cast<unsigned char>(*at_) < 0x20) ok = false;
            ++at_;
        }
        if (at_ >= end_) ok = false;
        if (!ok) return {};
        return {start, std::size_t(at_++ - start)};
    }
    float number() {
        skipSpace();
        const char* start = at_;
        while (at_ < end_ && ((*at_ >= '0' && *at_ <= '9') || *at_ == '-' || *at_ == '+' || *at_ == '.' ||
                              *at_ == 'e' || *at_ == 'E'))
            ++at_;
        const std::optional<double> value = readJsonNumberAsDouble(std::string_view(start, std::size_t(at_ - start)));
        const std::optional<float> rounded = value ? floatOfNumber(*value) : std::nullopt;
        if (!rounded) ok = false;
        return rounded.value_or(0.0f);
    }
    point3 vec3() {
        point3 v;
        expect('[');
        v.x = number();
        expect(',');
        v.y = number();
        expect(',');
        v.z = number();
        expect(']');
        return v;
    }
    bool boolean() {
        skipSpace();
        for (const std::string_view literal : {std::string_view("true"), std::string_view("false")}) {
            if (std::string_view(at_, std::size_t(end_ - at_)).starts_with(literal)) {
                at_ += literal.size();
                return literal == "true";
            }
        }
        ok = false;
        return false;
    }

private:
    const char* at_;
    const char* begin_;
    const char* end_;
};

}  // namespace

std::optional<PlainObject> readPlainObject(std::string_view text) {
    Cursor cursor(text);
    PlainObject object;
    std::string_view type;
    std::uint32_t seen = 0;
    cursor.expect('{');
    do {
        const std::optional<Key> key = keyOf(cursor.plainString());
        if (!cursor.ok || !key || (seen & *key)) return std::nullopt;
        seen |= *key;
        cursor.expect(':');
        switch (*key) {
            case kType: type = cursor.plainString(); break;
            case kCenter: case kBase: object.points[0] = cursor.vec3(); break;
            case kTop: object.points[1] = cursor.vec3(); break;
            case kVertices:
                cursor.expect('[');
                object.points[0] = cursor.vec3();
                cursor.expect(',');
                object.points[1] = cursor.vec3();
                cursor.expect(',');
                object.points[2] = cursor.vec3();
                cursor.expect(']');
                break;
            case kRadius: object.radius = cursor.number(); break;
            case kMaterial: object.material = cursor.plainString(); break;
            case kCaps: object.caps = cursor.boolean(); break;
        }
        if (!cursor.ok) return std::nullopt;
    } while (cursor.take(','));
    cursor.expect('}');
    if (!cursor.ok) return std::nullopt;

    // A kind's required keys are all of its keys but caps.
    std::uint32_t keys = 0;
    if (type == "sphere") object.kind = PlainObject::Kind::Sphere, keys = kSphereKeys;
    else if (type == "triangle") object.kind = PlainObject::Kind::Triangle, keys = kTriangleKeys;
    else if (type == "cylinder") object.kind = PlainObject::Kind::Cylinder, keys = kCylinderKeys;
    else return std::nullopt;
    if ((seen & ~keys) || (seen | kCaps) != (keys | kCaps)) return std::nullopt;
    object.length = cursor.offset();
    return object;
}

}  // namespace rt
