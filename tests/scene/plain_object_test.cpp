// The objects' fast path (plain_object_text.h) against the tree path it
// bypasses. Every entry of "objects" goes through both: ObjectParser::parse on
// the entry's tree (the oracle, the only path before the fast one existed)
// and, as the loader does it, parsePlain on its text with parse as the
// fallback. Both must build the same Scene to the bit and the same warnings,
// and parsePlain may take only entries the tree path accepts without a word.
#include <algorithm>
#include <bit>
#include <cstdio>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "input_file.h"
#include "object_array_text.h"
#include "json_document.h"
#include "plain_object_text.h"
#include "scene_loader.h"
#include "scene_sections.h"
#include "scene_test_util.h"

namespace rt {
namespace {

namespace fs = std::filesystem;

// Bitwise, so -0 against 0 or a float one ulp off is a difference.
bool sameBits(float a, float b) { return std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b); }
bool sameBits(vec3 a, vec3 b) { return sameBits(a.x, b.x) && sameBits(a.y, b.y) && sameBits(a.z, b.z); }

void expectSameGeometry(const Scene& a, const Scene& b, const std::string& what) {
    ASSERT_EQ(a.spheres.size(), b.spheres.size()) << what;
    for (std::size_t i = 0; i < a.spheres.size(); ++i) {
        const Sphere &x = a.spheres[i], &y = b.spheres[i];
        EXPECT_TRUE(sameBits(x.center, y.center) && sameBits(x.radius, y.radius) && x.material == y.material)
            << what << ": sphere " << i;
    }
    ASSERT_EQ(a.triangles.size(), b.triangles.size()) << what;
    for (std::size_t i = 0; i < a.triangles.size(); ++i) {
        const Triangle &x = a.triangles[i], &y = b.triangles[i];
        EXPECT_TRUE(sameBits(x.v0, y.v0) && sameBits(x.v1, y.v1) && sameBits(x.v2, y.v2) &&
                    x.material == y.material && x.normals == y.normals)
            << what << ": triangle " << i;
    }
    ASSERT_EQ(a.cylinders.size(), b.cylinders.size()) << what;
    for (std::size_t i = 0; i < a.cylinders.size(); ++i) {
        const Cylinder &x = a.cylinders[i], &y = b.cylinders[i];
        EXPECT_TRUE(sameBits(x.base, y.base) && sameBits(x.top, y.top) && sameBits(x.radius, y.radius) &&
                    x.caps == y.caps && x.material == y.material)
            << what << ": cylinder " << i;
    }
    EXPECT_EQ(a.vertexNormals.size(), b.vertexNormals.size()) << what;
}

struct BothPaths {
    Scene tree, fast;                          // built by parse alone, and as the loader builds it
    std::vector<std::string> treeWarnings, fastWarnings;
    std::vector<std::optional<std::string>> treeErrors;  // per entry
    std::size_t taken = 0;                     // entries parsePlain read
    bool streamed = false;
};

// Both paths over the "objects" of `text`, whose "materials" must come first.
BothPaths parseBothWays(const std::string& text, const fs::path& baseDir) {
    BothPaths both;
    const std::string file = "test.json";
    const Location top(file);
    const Location objectsAt = top.key("objects");
    const SceneReadScope scope(baseDir);
    std::optional<ObjectParser> treeParser, fastParser;
    bool takenNow = false;
    const ArrayStream stream{
        "objects",
        [&](const Json& soFar) {
            if (const auto materials = soFar.find("materials"); materials != soFar.end()) {
                both.tree.materials = both.fast.materials = parseMaterials(*materials, top.key("materials"));
            }
            treeParser.emplace(both.tree, baseDir, objectsAt);
            fastParser.emplace(both.fast, baseDir, objectsAt);
            return both.streamed = true;
        },
        [&](Json entry, std::size_t index) {
            std::optional<std::string> treeError;
            try {
                treeParser->parse(entry, index);
            } catch (const SceneError& error) {
                treeError = error.what();
            }
            both.treeErrors.push_back(treeError);
            if (std::exchange(takenNow, false)) {
                EXPECT_FALSE(treeError) << "parsePlain took entry " << index << ", which the tree path refuses: "
                                        << *treeError;
                return;
            }
            try {
                fastParser->parse(entry, index);
            } catch (const SceneError&) {
            }
        },
        [&](std::string_view entryText, std::size_t index) {
            // Reported as not taken, so the tree is still built for the oracle.
            takenNow = fastParser->parsePlain(entryText, index);
            both.taken += takenNow;
            return false;
        }};
    try {
        parseJsonDocument(text, text.size(), file, &stream);
    } catch (const SceneError& error) {
        // Thrown while an entry's tree was built (a syntax error in it): parsePlain must have left it.
        EXPECT_FALSE(takenNow) << "parsePlain took an entry the tree path finds malformed: " << error.what();
        throw;
    }
    if (treeParser) {
        treeParser->finish(both.treeWarnings);
        fastParser->finish(both.fastWarnings);
    }
    return both;
}

std::string readFile(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

std::vector<fs::path> goodSceneFiles() {
    std::vector<fs::path> files;
    for (const fs::path& dir : {fs::path(RT_SCENES_DIR), fs::path(RT_SCENES_DIR) / "stress",
                               fs::path(RT_SCENE_CORPUS_DIR) / "good"}) {
        for (const auto& entry : fs::directory_iterator(dir))
            if (entry.path().extension() == ".json") files.push_back(entry.path());
    }
    return files;
}

TEST(ScenePlainObjects, EveryGoodSceneBuildsTheSameByBothPaths) {
    std::size_t taken = 0, files = 0;
    for (const fs::path& path : goodSceneFiles()) {
        std::string text = readFile(path);
        if (text.starts_with("\xEF\xBB\xBF")) text.erase(0, 3);
        const BothPaths both = parseBothWays(text, path.parent_path());
        if (!both.streamed) continue;  // "objects" empty or not an array
        ++files;
        taken += both.taken;
        for (const auto& error : both.treeErrors) EXPECT_FALSE(error) << path << ": " << *error;
        expectSameGeometry(both.tree, both.fast, path.string());
        EXPECT_EQ(both.treeWarnings, both.fastWarnings) << path;
        // And the loader, which skips the entries parsePlain takes inside simdjson's array.
        const LoadedScene loaded = loadSceneFile(path);
        expectSameGeometry(both.tree, loaded.scene, "loading " + path.string());
    }
    EXPECT_GE(files, 20u);
    EXPECT_GT(taken, 100u);  // whitted1980 alone has 130 plain entries
}

// Random entries of the three plain kinds in every spelling JSON allows, and
// entries each off by one irregularity the fast path must leave to the tree.
class EntryWriter {
public:
    explicit EntryWriter(std::uint32_t seed) : random_(seed) {}

    std::string entry() {
        const int kind = pick(3);
        std::vector<std::pair<std::string, std::string>> members;
        members.push_back({"type", quote(kind == 0 ? "sphere" : kind == 1 ? "triangle" : "cylinder")});
        if (kind == 0) {
            members.push_back({"center", vec()});
            members.push_back({"radius", positive()});
        } else if (kind == 1) {
            members.push_back({"vertices", "[" + vec() + comma() + vec() + comma() + vec() + space() + "]"});
        } else {
            members.push_back({"base", vec()});
            members.push_back({"top", vec()});
            members.push_back({"radius", positive()});
            if (pick(2)) members.push_back({"caps", pick(2) ? "true" : "false"});
        }
        members.push_back({"material", quote(kMaterials[pick(5)])});
        if (pick(4) == 0) spoil(members);
        std::shuffle(members.begin(), members.end(), random_);
        std::string text = "{" + space();
        for (std::size_t i = 0; i < members.size(); ++i) {
            if (i) text += comma();
            text += members[i].first.starts_with("\"") ? members[i].first : quote(members[i].first);
            text += space() + ":" + space() + members[i].second;
        }
        return text + space() + "}";
    }

    // As JSON text. "\xC3\xBC" is U+00FC; the last two are the names a\b and a\\b,
    // so a reader comparing the raw text finds the wrong one.
    static constexpr const char* kMaterials[] = {"m", "glass ball", "\xC3\xBC", "a\\\\b", "a\\\\\\\\b"};

private:
    int pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(random_); }

    std::string space() {
        static const char* const kSpaces[] = {"", "", " ", "\n  ", "\t", "\r\n", "   "};
        return kSpaces[pick(7)];
    }
    std::string comma() { return space() + "," + space(); }
    static std::string quote(std::string_view s) { return "\"" + std::string(s) + "\""; }

    // A number in one of JSON's spellings; all name finite floats.
    std::string number() {
        const double value = std::uniform_real_distribution<double>(-50.0, 50.0)(random_);
        char buffer[64];
        switch (pick(7)) {
            case 0: return std::to_string(pick(200) - 100);  // an integer
            case 1: std::snprintf(buffer, sizeof buffer, "%.3e", value); break;
            case 2: std::snprintf(buffer, sizeof buffer, "%.3E", value); break;
            case 3: std::snprintf(buffer, sizeof buffer, "%.17g", value); break;
            case 4: std::snprintf(buffer, sizeof buffer, "%.25f", value); break;  // past double precision
            case 5: return pick(2) ? "-0" : "0.0e0";
            default: std::snprintf(buffer, sizeof buffer, "%.5f", value); break;
        }
        return buffer;
    }
    std::string positive() {
        static const char* const kRadii[] = {"1", "0.5", "2e-3", "1.5E+1", "3.4028234e38", "1.5e-45", "0.1000000000000000055511151231257827"};
        return pick(2) ? kRadii[pick(7)] : std::to_string(pick(9) + 1) + "." + std::to_string(pick(1000));
    }
    std::string vec() { return "[" + space() + number() + comma() + number() + comma() + number() + space() + "]"; }

    // One irregularity: each is something parse() refuses, warns about, or
    // accepts in a spelling the fast path does not read; the last four are
    // syntax errors (the whole scene fails), written only when asked for.
    void spoil(std::vector<std::pair<std::string, std::string>>& members) {
        auto& victim = members[std::size_t(pick(int(members.size())))];
        switch (pick(syntaxErrors ? 23 : 19)) {
            case 0: members.push_back({"radiuss", "1"}); break;                    // unknown key
            case 1: members.push_back(victim); break;                                // duplicate key
            case 2: members.erase(members.begin() + pick(int(members.size()))); break;  // missing key
            case 3: victim.second = "\"1\""; break;                                  // wrong type
            case 4: victim.second = "[1, 2]"; break;
            case 5: victim.second = "null"; break;
            case 6: victim.second = "1e39"; break;                                   // beyond a float
            case 7: victim.second = "1e-46"; break;                                  // underflows a float
            case 8: victim.second = "-0"; break;                                     // radius not > 0
            case 9: victim.second = "\"\\u006d\""; break;                           // "m", escaped
            case 10: victim.first = "\"\\u0074ype\""; break;                         // "type", escaped
            case 11: victim.second = "\"undefined\""; break;                         // no such material
            case 12: victim.second = "[[0,0,0],[1,1,1],[2,2,2]]"; break;             // zero area
            case 13: victim.second = "[[0,0,0],[0,0,0],[0,0,0]]"; break;
            case 14: victim.second = "\"mesh\""; break;                              // not plain
            case 15: victim.second = "1"; break;
            case 16: victim.second = "18446744073709551616"; break;                  // past uint64
            case 17: members.push_back(members[0].second == "\"cylinder\"" ? std::pair{"center", "[0, 0, 0]"}
                                                                             : std::pair{"caps", "true"});
                break;                                                               // another kind's key
            case 18:                                                                 // base == top
                for (auto& member : members)
                    if (member.first == "base" || member.first == "top") member.second = "[1, -2e0, 3.0]";
                break;
            case 19: victim.second = "[1, 2, 3,]"; break;
            case 20: victim.second = "01"; break;
            case 21: victim.second = "tru"; break;
            default: victim.second = "1e999"; break;                                 // beyond a double
        }
    }

public:
    bool syntaxErrors = false;

private:
    std::mt19937 random_;
};

std::string sceneOf(const std::vector<std::string>& entries, bool materialsFirst) {
    std::string materials = "\"materials\": {";
    for (const char* name : EntryWriter::kMaterials) materials += std::string(materials.back() == '{' ? "" : ", ") + "\"" + name + "\": {}";
    materials += "}";
    std::string objects = "\"objects\": [";
    for (std::size_t i = 0; i < entries.size(); ++i) objects += (i ? ",\n" : "\n") + entries[i];
    objects += "]";
    return "{\"camera\": {\"eye\": [0, 0, -5], \"look_at\": [0, 0, 0]},\n" +
           (materialsFirst ? materials + ",\n" + objects : objects + ",\n" + materials) + "}";
}

TEST(ScenePlainObjects, RandomEntriesBuildTheSameByBothPaths) {
    std::size_t taken = 0, refused = 0, entries = 0;
    for (std::uint32_t seed = 1; seed <= 300; ++seed) {
        EntryWriter writer(seed);
        writer.syntaxErrors = seed % 8 == 0;
        std::vector<std::string> scene;
        for (int i = 0; i < 20; ++i) scene.push_back(writer.entry());
        const std::string text = sceneOf(scene, true);
        std::optional<BothPaths> both;
        try {
            both = parseBothWays(text, ".");
        } catch (const SceneError&) {
            // A syntax error, thrown while the entry's tree is built: the fast path
            // must not have taken that entry (checked there by the tree's absence).
            continue;
        }
        entries += both->treeErrors.size();
        taken += both->taken;
        for (const auto& error : both->treeErrors) refused += bool(error);
        expectSameGeometry(both->tree, both->fast, "seed " + std::to_string(seed));
        EXPECT_EQ(both->treeWarnings, both->fastWarnings) << "seed " << seed;

        // The loader against the same scene with "objects" first, which is never streamed:
        // the same Scene and warnings, or the same message.
        std::optional<LoadedScene> fast, tree;
        std::string fastError, treeError;
        try { fast = test::parseText(text); } catch (const SceneError& e) { fastError = e.what(); }
        try { tree = test::parseText(sceneOf(scene, false)); } catch (const SceneError& e) { treeError = e.what(); }
        ASSERT_EQ(fastError, treeError) << "seed " << seed;
        if (fast && tree) {
            expectSameGeometry(tree->scene, fast->scene, "loading, seed " + std::to_string(seed));
            EXPECT_EQ(tree->warnings, fast->warnings) << "seed " << seed;
        }
    }
    // The generator must exercise both outcomes, or the comparison proves nothing.
    EXPECT_GT(taken, entries / 3);
    EXPECT_GT(refused, 100u);
}

// A fast read that disagrees with the grammar would desynchronise the array
// that skips it: the length is the object's own, to its closing brace.
TEST(ScenePlainObjects, LengthEndsAtTheClosingBrace) {
    const std::string entry = R"({ "type" : "sphere" , "center":[1,2,3], "radius": 1, "material": "a}b" })";
    const auto object = readPlainObject(entry + ", {\"type\": 1}]");
    ASSERT_TRUE(object);
    EXPECT_EQ(object->length, entry.size());
    EXPECT_EQ(object->material, "a}b");
}

TEST(ScenePlainObjects, TextEndingInsideTheEntryIsLeftToTheTree) {
    const std::string entry = R"({"type": "sphere", "center": [1, 2, 3], "radius": 1, "material": "m"})";
    for (std::size_t cut = 0; cut < entry.size(); ++cut)
        EXPECT_FALSE(readPlainObject(std::string_view(entry).substr(0, cut))) << cut;
    EXPECT_TRUE(readPlainObject(entry));
}

// The range reader (object_array_text.h) against the text path, which walks
// the whole document with simdjson and is the oracle: for any text, both give
// the same Scene to the bit and the same warnings, or the same message.
constexpr ObjectArrayOptions kTextPathOnly{SIZE_MAX, 1, 1};

struct Outcome {
    std::optional<LoadedScene> loaded;
    std::string error;
};

Outcome parseWith(const std::string& text, const fs::path& baseDir, const ObjectArrayOptions& options) {
    Outcome outcome;
    try {
        outcome.loaded = parseScene(text, "test.json", baseDir, options);
    } catch (const SceneError& error) {
        outcome.error = error.what();
    }
    return outcome;
}

void expectSameOutcome(const Outcome& expected, const Outcome& got, const std::string& what) {
    ASSERT_EQ(expected.error, got.error) << what;
    ASSERT_EQ(bool(expected.loaded), bool(got.loaded)) << what;
    if (!expected.loaded) return;
    expectSameGeometry(expected.loaded->scene, got.loaded->scene, what);
    EXPECT_EQ(expected.loaded->warnings, got.loaded->warnings) << what;
    EXPECT_EQ(expected.loaded->scene.materials.size(), got.loaded->scene.materials.size()) << what;
    EXPECT_EQ(expected.loaded->scene.lights.size(), got.loaded->scene.lights.size()) << what;
}

// Ranges as small as one byte, so that even a short text is cut wherever a cut can fall.
void expectRangesAgree(const std::string& text, const fs::path& baseDir, const std::string& what) {
    const Outcome expected = parseWith(text, baseDir, kTextPathOnly);
    for (const unsigned threads : {1u, 2u, 3u, 7u}) {
        for (const std::size_t minRange : {std::size_t(1), std::size_t(61), std::size_t(1000)}) {
            expectSameOutcome(expected, parseWith(text, baseDir, {0, threads, minRange}),
                              what + ", " + std::to_string(threads) + " threads, ranges >= " +
                                  std::to_string(minRange) + " bytes");
        }
    }
}

// Whether the range reader itself took the text (it gives up, and the text path reads it, otherwise).
bool rangesTake(const std::string& text, unsigned threads = 3, std::size_t minRange = 1) {
    const auto open = findTopLevelValue(text, "objects");
    return open && text[*open] == '[' && readObjectArrayText(text, *open, threads, minRange);
}

TEST(SceneObjectRanges, RandomScenesBuildWhatTheWholeDocumentBuilds) {
    std::size_t taken = 0, failed = 0;
    for (std::uint32_t seed = 1; seed <= 120; ++seed) {
        EntryWriter writer(seed);
        writer.syntaxErrors = seed % 6 == 0;
        std::vector<std::string> entries;
        for (int i = 0; i < 12 + int(seed % 40); ++i) entries.push_back(writer.entry());
        const std::string text = sceneOf(entries, seed % 3 != 0);
        taken += rangesTake(text);
        failed += !parseWith(text, ".", kTextPathOnly).error.empty();
        expectRangesAgree(text, ".", "seed " + std::to_string(seed));
    }
    EXPECT_GT(taken, 60u);  // the reader must run, or the comparison proves nothing
    EXPECT_GT(failed, 20u);
}

TEST(SceneObjectRanges, EverySceneFileBuildsWhatTheWholeDocumentBuilds) {
    std::size_t files = 0;
    for (const fs::path& path : goodSceneFiles()) {
        expectRangesAgree(readFile(path), path.parent_path(), path.string());
        ++files;
    }
    for (const auto& entry : fs::directory_iterator(fs::path(RT_SCENE_CORPUS_DIR) / "bad")) {
        if (entry.path().extension() != ".json") continue;
        expectRangesAgree(readFile(entry.path()), entry.path().parent_path(), entry.path().string());
        ++files;
    }
    EXPECT_GT(files, 150u);
}

// Texts made to mislead a reader that cuts the array by its bytes: each must
// still load as the whole document loads (and the guesses must be refused).
TEST(SceneObjectRanges, MisleadingTextIsReadAsTheWholeDocumentReadsIt) {
    const std::string sphere = R"({"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m"})";
    auto many = [&](const std::string& entry, int n) {
        std::string list;
        for (int i = 0; i < n; ++i) list += (i ? ", " : "") + entry;
        return list;
    };
    const std::string fooling = R"({"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "x}, {y"})";
    const std::string materials = R"("materials": {"m": {}, "x}, {y": {}, "a\"b": {}})";
    auto scene = [&](const std::string& objects, const std::string& after = "") {
        return R"({"camera": {"eye": [0, 0, -5], "look_at": [0, 0, 0]}, )" + materials + R"(, "objects": [)" +
               objects + "]" + after + "}";
    };
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"a material name that looks like a cut", scene(many(sphere, 20) + ", " + many(fooling, 20))},
        {"an escaped quote in a name", scene(many(R"({"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "a\"b"})", 30))},
        {"an entry holding an array of objects", scene(many(sphere, 10) + R"(, {"type": "sphere", "x": [{"a": 1}, {"b": 2}, {"c": 3}]}, )" + many(sphere, 10))},
        {"objects twice", scene(many(sphere, 10), R"(, "objects": [])")},
        {"a trailing comma", scene(many(sphere, 10) + ",")},
        {"a missing comma", scene(many(sphere, 5) + " " + many(sphere, 5))},
        {"an entry that is not an object", scene(many(sphere, 5) + ", 17, " + many(sphere, 5))},
        {"an array after the objects", scene(many(sphere, 10), R"(, "lights": [{"position": [0, 5, 0]}, {"position": [0, 6, 0]}])")},
        {"text after the document", scene(many(sphere, 10)) + " {}"},
        {"a byte order mark", "\xEF\xBB\xBF" + scene(many(sphere, 10))},
        {"a mesh among spheres", scene(many(sphere, 10) + R"(, {"type": "mesh", "file": "no_such.obj", "material": "m"})")},
        {"an empty array", scene("")},
        {"blank array", scene("  \n ")},
        {"a cut inside a number", scene(many(R"({"type":"sphere","center":[12345678.5,0,0],"radius":1,"material":"m"})", 30))},
        {"a zero-area triangle and a zero-length cylinder", scene(many(sphere, 5) + R"(, {"type": "triangle", "vertices": [[0,0,0],[1,1,1],[2,2,2]], "material": "m"}, {"type": "cylinder", "base": [1,1,1], "top": [1,1,1], "radius": 1, "material": "m"}, )" + many(sphere, 5))},
        {"an unknown material", scene(many(sphere, 5) + R"(, {"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "nope"})")},
        {"a syntax error after an object error", scene(R"({"type": "sphere", "center": [0, 0, 0], "radius": 0, "material": "m"}, )" + many(sphere, 5) + R"(, {"type": tru})")},
        {"the document not an object", "[" + many(sphere, 10) + "]"},
        {"invalid UTF-8 in a name", scene(many(sphere, 5) + ", " + R"({"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m)" + "\xC3" + R"("})")},
        {"a control character in a name", scene(many(sphere, 5) + ", " + R"({"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m)" + "\x01" + R"("})")},
        {"an unclosed string", scene(many(sphere, 5) + R"(, {"type": "sphere", "material": "m)")},
    };
    for (const auto& [what, text] : cases) expectRangesAgree(text, ".", what);
    EXPECT_TRUE(rangesTake(scene(many(sphere, 40))));
    EXPECT_FALSE(rangesTake(scene(many(sphere, 20) + ", " + many(fooling, 20)), 4, 1)) << "a wrong cut must be refused";
    EXPECT_FALSE(rangesTake(scene(many(sphere, 10) + ",")));
    // Past 4096 entries that are not plain in one range the reader gives up (each
    // costs it far more memory than its text), and the text path reads them.
    const std::string escaped = R"({"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "\u006d"})";
    EXPECT_TRUE(rangesTake(scene(many(escaped, 4000)), 1, 1));
    EXPECT_FALSE(rangesTake(scene(many(escaped, 4100)), 1, 1));
    const Outcome irregular = parseWith(scene(many(escaped, 4100)), ".", {0, 1, 1});
    ASSERT_TRUE(irregular.loaded) << irregular.error;
    EXPECT_EQ(irregular.loaded->scene.spheres.size(), 4100u);
    EXPECT_FALSE(rangesTake(scene(many(sphere, 5) + " " + many(sphere, 5))));
}

// Whatever cuts the reader makes, a result it gives is the one a single range
// reads: the same entries at the same offsets, and the same end. A cut inside
// an entry that holds a complete, closed list of plain objects reads a false
// range that is consistent on its own; only the chain of ranges refutes it.
TEST(SceneObjectRanges, AnyCutGivesTheEntriesOfOneRange) {
    const std::string sphere = R"({"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m"})";
    std::string objects;
    for (int i = 0; i < 8; ++i) objects += sphere + ", ";
    objects += R"({"type": "sphere", "x": [)" + sphere + ", " + sphere + ", " + sphere + "]}";
    for (int i = 0; i < 8; ++i) objects += ", " + sphere;
    const std::string text = R"({"materials": {"m": {}}, "objects": [)" + objects + "]}";
    const std::size_t open = *findTopLevelValue(text, "objects");
    const auto whole = readObjectArrayText(text, open, 1, 1);
    ASSERT_TRUE(whole);
    ASSERT_EQ(whole->ranges.size(), 1u);
    ASSERT_EQ(whole->ranges[0].size(), 17u);
    int refused = 0;
    for (unsigned threads = 2; threads <= 40; ++threads) {
        const auto cut = readObjectArrayText(text, open, threads, 1);
        refused += !cut;
        if (!cut) continue;
        std::vector<std::size_t> offsets;
        for (const auto& range : cut->ranges)
            for (const auto& entry : range) offsets.push_back(entry.offset);
        ASSERT_EQ(offsets.size(), 17u) << threads << " threads";
        for (std::size_t i = 0; i < offsets.size(); ++i) EXPECT_EQ(offsets[i], whole->ranges[0][i].offset) << i;
        EXPECT_EQ(cut->close, whole->close) << threads << " threads";
    }
    EXPECT_GT(refused, 0) << "no cut fell inside the entry that holds a list";
}

// Nesting at the text path's limit: an entry as deep as the limit allows loads,
// one level more is refused, by whichever reader.
TEST(SceneObjectRanges, NestingLimitIsTheWholeDocumentsLimit) {
    for (std::size_t depth = kMaxJsonNesting - 4; depth <= kMaxJsonNesting + 1; ++depth) {
        std::string deep;
        for (std::size_t i = 1; i < depth; ++i) deep += "[";
        for (std::size_t i = 1; i < depth; ++i) deep += "]";
        const std::string text = R"({"camera": {"eye": [0, 0, -5], "look_at": [0, 0, 0]}, "materials": {"m": {}}, "objects": [)"
                                 R"({"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m"}, {"x": )" +
                                 deep + "}]}";
        const Outcome expected = parseWith(text, ".", kTextPathOnly);
        expectRangesAgree(text, ".", "entry nesting " + std::to_string(depth));
        // The document, the array and the entry's own levels: the entry's first
        // level is the document's third.
        EXPECT_NE(expected.error.find(depth + 2 > kMaxJsonNesting ? "nest deeper" : "missing required key \"type\""),
                  std::string::npos)
            << depth << ": " << expected.error;
    }
}

}  // namespace
}  // namespace rt
