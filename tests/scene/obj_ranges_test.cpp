// The OBJ reader's ranges (obj_text.h: a large file read in ranges of lines
// on several threads) against its one pass over the whole file, the oracle
// (tests/mesh_formats compares that pass with tinyobjloader): for any text,
// both give the same mesh to the bit and make the same hook calls in the
// same order, or throw the same message after the same calls.
#include <bit>
#include <algorithm>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "obj_text.h"
#include "scene_loader.h"

namespace rt {
namespace {

struct Read {
    std::optional<ObjText> obj;
    std::string error;
    std::vector<std::string> calls;  // "use NAME -> id" and "library FILES", in order
};

// With options, through parseObjText; with `ranges`, by the ranges alone
// (then no obj and no error where they give up).
Read readWith(const std::string& text, bool smooth, const ObjReadOptions& options, std::size_t ranges = 0) {
    Read read;
    int32_t next = 0;
    const ObjMaterialHooks hooks{
        [&](std::string_view files) {
            read.calls.push_back("library " + std::string(files));
            if (files == "bad.mtl") throw SceneError("test.obj: bad.mtl cannot be read");
        },
        [&](std::string_view name) {
            read.calls.push_back("use " + std::string(name) + " -> " + std::to_string(next));
            if (name == "bad") throw SceneError("test.obj: no material bad");
            return next++;
        }};
    const std::string file = "test.json";
    try {
        if (ranges == 0) {
            read.obj = parseObjText(text, "test.obj", Location(file), smooth, hooks, options);
        } else {
            read.obj = parseObjTextInRanges(text, "test.obj", Location(file), smooth, hooks, ranges);
        }
    } catch (const SceneError& error) {
        read.error = error.what();
    }
    return read;
}

bool sameBits(const std::vector<float>& a, const std::vector<float>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (std::bit_cast<std::uint32_t>(a[i]) != std::bit_cast<std::uint32_t>(b[i])) return false;
    return true;
}

void expectSameRead(const Read& expected, const Read& got, const std::string& what) {
    EXPECT_EQ(expected.error, got.error) << what;
    EXPECT_EQ(expected.calls, got.calls) << what;
    ASSERT_EQ(bool(expected.obj), bool(got.obj)) << what;
    if (!expected.obj) return;
    EXPECT_TRUE(sameBits(expected.obj->vertices, got.obj->vertices)) << what;
    EXPECT_TRUE(sameBits(expected.obj->normals, got.obj->normals)) << what;
    ASSERT_EQ(expected.obj->corners.size(), got.obj->corners.size()) << what;
    for (std::size_t i = 0; i < expected.obj->corners.size(); ++i) {
        EXPECT_EQ(expected.obj->corners[i].vertex, got.obj->corners[i].vertex) << what << ", corner " << i;
        EXPECT_EQ(expected.obj->corners[i].normal, got.obj->corners[i].normal) << what << ", corner " << i;
    }
    EXPECT_EQ(expected.obj->material, got.obj->material) << what;
}

// Random OBJ text: every line kind the reader knows and some it skips,
// indices of every form (absolute, negative, forward), polygons, and, in
// some files, one fault of the kinds the reader reports.
class ObjWriter {
public:
    explicit ObjWriter(std::uint32_t seed) : random_(seed) {}

    // Forward indices are made good by elements appended at the end, so that
    // a file without a fault loads. With `smooth`, every corner names a normal.
    std::string file(int lines, bool withFault, bool smooth = false) {
        smooth_ = smooth;
        std::string text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nvt 0 0\n";
        vertices_ = 3, normals_ = 1, texcoords_ = 1;
        const int faultAt = withFault ? pick(lines) : -1;
        for (int i = 0; i < lines; ++i) text += i == faultAt ? fault() : line();
        for (; vertices_ < maxNamed_[0]; ++vertices_) text += "v 1 2 3\n";
        for (; texcoords_ < maxNamed_[1]; ++texcoords_) text += "vt 0 1\n";
        for (; normals_ < maxNamed_[2]; ++normals_) text += "vn 0 1 0\n";
        if (pick(2)) text.pop_back();  // the last line without its newline
        return text;
    }

private:
    int pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(random_); }
    std::string end() { return pick(5) ? "\n" : "\r\n"; }
    std::string number() {
        static const char* const kNumbers[] = {"0", "-1.5", "2e-3", "+4", "0.333333343", "1e30", "-0", "7.25"};
        return pick(3) ? std::to_string(pick(2000) - 1000) + "." + std::to_string(pick(1000)) : kNumbers[pick(8)];
    }
    // An index to an element of which `defined` exist so far (of about `expected` in the file).
    std::string index(int kind, int defined) {
        const int form = pick(8);
        if (defined > 0 && form < 5) return std::to_string(1 + pick(defined));
        if (defined > 0 && form < 7) return "-" + std::to_string(1 + pick(defined));
        const int forward = defined + 1 + pick(3);
        maxNamed_[kind] = std::max(maxNamed_[kind], forward);
        return std::to_string(forward);
    }
    std::string line() {
        switch (pick(14)) {
            case 0: case 1: case 2:
                ++vertices_;
                return "v " + number() + " " + number() + " " + number() + (pick(6) ? "" : " 1") + end();
            case 3:
                ++normals_;
                return "vn " + number() + " " + number() + " " + number() + end();
            case 4:
                ++texcoords_;
                return "vt " + number() + " " + number() + end();
            case 5: return pick(2) ? "# a comment f 1 2 3" + end() : end();
            case 6: return std::string(pick(2) ? "o part" : pick(2) ? "g group" : "s 1") + end();
            case 7: return pick(4) ? "usemtl m" + std::to_string(pick(4)) + end() : "mtllib a.mtl  b.mtl" + end();
            default: {
                const int corners = 3 + (pick(4) == 0 ? pick(4) : 0);
                const int style = smooth_ ? 2 + pick(2) : pick(4);
                std::string f = "f";
                for (int c = 0; c < corners; ++c) {
                    std::string corner = index(0, vertices_);
                    if (style == 1) corner += "/" + index(1, texcoords_);
                    if (style == 2) corner += "//" + index(2, normals_);
                    if (style == 3) corner += "/" + index(1, texcoords_) + "/" + index(2, normals_);
                    f += (pick(3) ? " " : "\t ") + corner;
                }
                return f + end();
            }
        }
    }
    std::string fault() {
        switch (pick(10)) {
            case 0: return "v 1 nan 2\n";
            case 1: return "f 1 2\n";
            case 2: return "f 0 1 2\n";
            case 3: return "f 1 2 x\n";
            case 4: return "f 1 2 99999999999999999999999\n";
            case 5: return "f 1 2 -" + std::to_string(vertices_ + 5) + "\n";
            case 9: return "f 1 2 " + std::to_string(vertices_ + 1000) + "\n";  // past the file's count
            case 6: return "usemtl bad\n";
            case 7: return "mtllib bad.mtl\n";
            default: return "mtllib\n";
        }
    }

    std::mt19937 random_;
    int vertices_ = 0, normals_ = 0, texcoords_ = 0;
    int maxNamed_[3] = {};  // the largest forward index of each kind
    bool smooth_ = false;
};

TEST(ObjRanges, RandomFilesReadAsTheWholeFilePassReadsThem) {
    int clean = 0, failed = 0, taken = 0;
    for (std::uint32_t seed = 1; seed <= 400; ++seed) {
        ObjWriter writer(seed);
        const bool smooth = seed % 7 == 0;
        const std::string text = writer.file(20 + int(seed % 120), seed % 4 == 0 || seed % 11 == 0, smooth);
        const Read expected = readWith(text, smooth, {1, 1});
        (expected.obj ? clean : failed) += 1;

        for (const unsigned threads : {2u, 3u, 5u, 8u}) {
            const std::string what = "seed " + std::to_string(seed) + ", " + std::to_string(threads) + " ranges";
            expectSameRead(expected, readWith(text, smooth, {threads, 1}), what);
            // Where the ranges alone finish, they must have read it as the whole-file pass does.
            const Read ranges = readWith(text, smooth, {}, threads);
            if (!ranges.obj && ranges.error.empty()) continue;  // they gave up
            ++taken;
            expectSameRead(expected, ranges, what + " alone");
        }
    }
    // Both outcomes, and the ranges finishing most clean files, or the comparison proves little.
    EXPECT_GT(clean, 100);
    EXPECT_GT(failed, 100);
    EXPECT_GT(taken, 3 * clean);
}

// A range that starts with a face naming vertices of the ranges before it,
// by negative and by positive index, and materials set in an earlier range.
TEST(ObjRanges, FacesNameWhatEarlierRangesDefined) {
    std::string text = "mtllib a.mtl\nusemtl first\n";
    for (int i = 0; i < 50; ++i) text += "v " + std::to_string(i) + " " + std::to_string(i % 7) + " 1\nvn 0 0 1\n";
    text += "f 1//1 2//2 3//3\n";
    for (int i = 0; i < 50; ++i) text += "f -1//-1 -2//-2 -3//-3\nf 1//1 25//25 50//50\n";
    text += "usemtl second\n";
    for (int i = 0; i < 50; ++i) text += "f -4//-4 -5//-5 -6//-6 -7//-7\n";
    const Read expected = readWith(text, true, {1, 1});
    ASSERT_TRUE(expected.obj) << expected.error;
    for (unsigned threads = 2; threads <= 16; ++threads) {
        expectSameRead(expected, readWith(text, true, {threads, 1}), std::to_string(threads) + " ranges");
        const Read ranges = readWith(text, true, {}, threads);
        ASSERT_TRUE(ranges.obj) << threads << " ranges gave up";
        expectSameRead(expected, ranges, std::to_string(threads) + " ranges alone");
    }
}

}  // namespace
}  // namespace rt
