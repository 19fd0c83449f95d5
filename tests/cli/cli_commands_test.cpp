// The CLI's conveniences through the real binary: scenes on stdin, validate,
// info, devices and device choice, progress output and --quiet.
#include <algorithm>
#include <cctype>
#include <cstdlib>

#include <gtest/gtest.h>

#include "cli_runner.h"

namespace rt::test {
namespace {

const char* kSmallScene = R"({"camera": {"eye": [0, 0, 0], "look_at": [0, 0, 1]},
  "render": {"width": 16, "height": 12},
  "lights": [{"type": "point", "position": [0, 5, 0]}],
  "materials": {"m": {"kd": [0.8, 0.1, 0.1]}},
  "objects": [{"type": "sphere", "center": [0, 0, 10], "radius": 2, "material": "m"}]})";

// Known bounds: sphere [0.5,1.5]x[1.5,2.5]x[2.5,3.5]; triangle reaching x = -4
// and z = 7; a y-axis cylinder of radius 1 from y = -2 to y = 0 at x = z = 0
// (its caps reach x, z = +-1).
const char* kBoundsScene = R"({"camera": {"eye": [0, 0, -10], "look_at": [0, 0, 0]},
  "lights": [{"type": "point", "position": [0, 5, 0]}, {"type": "point", "position": [0, 5, 1]}],
  "materials": {"a": {}, "b": {}, "c": {}},
  "objects": [
    {"type": "sphere", "center": [1, 2, 3], "radius": 0.5, "material": "a"},
    {"type": "triangle", "vertices": [[-4, 0, 0], [0, 1, 7], [1, 0, 0]], "material": "b"},
    {"type": "cylinder", "base": [0, -2, 0], "top": [0, 0, 0], "radius": 1, "material": "c"}]})";

TEST(CliCommands, RenderReadsTheSceneFromStdin) {
    TempDir dir;
    writeText(dir.path / "scene.json", kSmallScene);
    CliResult fromStdin = runRaytrace({"render", "-", "-o", "stdin.exr", "-q"}, dir.path, "", dir.path / "scene.json");
    ASSERT_EQ(fromStdin.exitCode, 0) << fromStdin.err;
    ASSERT_EQ(runRaytrace({"render", "scene.json", "-o", "file.exr", "-q"}, dir.path).exitCode, 0);
    EXPECT_EQ(readImage(dir.path / "stdin.exr").values, readImage(dir.path / "file.exr").values);
}

TEST(CliCommands, ValidateSaysOkWithoutRendering) {
    TempDir dir;
    writeText(dir.path / "scene.json", kSmallScene);
    CliResult r = runRaytrace({"validate", "scene.json"}, dir.path);
    EXPECT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(r.out, "scene.json: ok\n");
}

TEST(CliCommands, ValidateReportsTheProblemAndExits2) {
    TempDir dir;
    writeText(dir.path / "bad.json", R"({"camera": {"eye": [0, 0, 0], "look_at": [0, 0, 1]}, "objects": [],
      "render": {"widht": 10}})");
    CliResult r = runRaytrace({"validate", "bad.json"}, dir.path);
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_EQ(r.err.rfind("error: bad.json", 0), 0u) << r.err;
    EXPECT_NE(r.err.find("width"), std::string::npos) << "no suggestion: " << r.err;
}

TEST(CliCommands, ValidateReadsStdin) {
    TempDir dir;
    writeText(dir.path / "scene.json", kSmallScene);
    CliResult r = runRaytrace({"validate", "-"}, dir.path, "", dir.path / "scene.json");
    EXPECT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(r.out, "<stdin>: ok\n");
}

TEST(CliCommands, InfoCountsPrimitivesAndBoundsTheGeometry) {
    TempDir dir;
    writeText(dir.path / "scene.json", kBoundsScene);
    CliResult r = runRaytrace({"info", "scene.json"}, dir.path);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    for (const char* line : {"spheres    1\n", "triangles  1\n", "cylinders  1\n", "lights     2\n",
                             "materials  3\n", "bounds     min [-4, -2, -1], max [1.5, 2.5, 7]\n"})
        EXPECT_NE(r.out.find(line), std::string::npos) << "missing " << line << " in\n" << r.out;
}

TEST(CliCommands, DevicesListsEachDeviceWithTypeDriverVersionAndUsability) {
    TempDir dir;
    CliResult r = runRaytrace({"devices"}, dir.path);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const ListedDevice& device = defaultDevice();
    EXPECT_NE(r.out.find(device.index + ": " + device.name + "\n"), std::string::npos) << r.out;
    const std::vector<std::string> types = {"CPU", "discrete GPU", "integrated GPU", "virtual GPU", "other"};
    EXPECT_NE(std::find(types.begin(), types.end(), device.type), types.end()) << device.type;
    for (const char* text : {"driver:", "vulkan:  1.", "usable:  yes"})
        EXPECT_NE(r.out.find(text), std::string::npos) << "missing " << text << " in\n" << r.out;
}

TEST(CliCommands, DeviceByIndexNameAndEnvironment) {
    TempDir dir;
    writeText(dir.path / "scene.json", kSmallScene);
    const ListedDevice& device = defaultDevice();
    std::string upper = device.name;
    std::transform(upper.begin(), upper.end(), upper.begin(), [](unsigned char c) { return char(std::toupper(c)); });
    for (const std::string& pref : {device.index, device.name, upper}) {
        CliResult r = runRaytrace({"render", "scene.json", "-o", "out.png", "--device", pref}, dir.path);
        EXPECT_EQ(r.exitCode, 0) << pref << ": " << r.err;
        EXPECT_NE(r.err.find("on " + device.name), std::string::npos) << r.err;
    }
    CliResult env = runRaytrace({"render", "scene.json", "-o", "env.png"}, dir.path,
                                "RAYTRACE_DEVICE=" + shellQuote(device.name));
    EXPECT_EQ(env.exitCode, 0) << env.err;
    EXPECT_NE(env.err.find("on " + device.name), std::string::npos) << env.err;
}

TEST(CliCommands, UnmatchedDeviceIsAUsageErrorNamingTheDevices) {
    TempDir dir;
    writeText(dir.path / "scene.json", kSmallScene);
    for (const std::string& prefix : {std::string(""), std::string("RAYTRACE_DEVICE=no-such-gpu")}) {
        std::vector<std::string> args = {"render", "scene.json", "-o", "out.png"};
        if (prefix.empty()) args.insert(args.end(), {"--device", "no-such-gpu"});
        CliResult r = runRaytrace(args, dir.path, prefix);
        EXPECT_EQ(r.exitCode, 2) << r.err;
        EXPECT_EQ(r.err.rfind("error: no device matches \"no-such-gpu\"", 0), 0u) << r.err;
        EXPECT_NE(r.err.find(defaultDevice().name), std::string::npos) << r.err;
        EXPECT_FALSE(std::filesystem::exists(dir.path / "out.png"));
    }
    CliResult index = runRaytrace({"render", "scene.json", "-o", "out.png", "--device", "7"}, dir.path);
    EXPECT_EQ(index.exitCode, 2) << index.err;
}

TEST(CliCommands, QuietPrintsNothing) {
    TempDir dir;
    writeText(dir.path / "scene.json", kSmallScene);
    CliResult r = runRaytrace({"render", "scene.json", "-o", "out.png", "--quiet"}, dir.path);
    EXPECT_EQ(r.exitCode, 0);
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(r.err, "");
}

TEST(CliCommands, NotATerminalGetsNoProgressBarOnlyTheSummary) {
    TempDir dir;
    // Long enough (well over the 0.5 s threshold) for a terminal to show the bar.
    CliResult r = runRaytrace({"render", (scenesDir() / "showcase.json").string(), "-o", "out.png"}, dir.path);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(r.err.find('\r'), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find('['), std::string::npos) << r.err;
    EXPECT_EQ(r.err.rfind("rendered 1920x1080 in ", 0), 0u) << r.err;
}

TEST(CliCommands, TerminalGetsABarWithPercentElapsedAndEta) {
    TempDir dir;
    // script(1) gives the command a pseudo-terminal; its transcript is our stdout.
    // The render must take well over the 0.5 s threshold on any device: 4K at
    // 64 bounces, one row per dispatch (the showcase at 1080p now takes about
    // 0.25 s of GPU time on lavapipe).
    std::vector<std::string> words = {raytraceBinary().string(), "render", (scenesDir() / "showcase.json").string(),
                                      "-o", "out.png", "--device", defaultDevice().index,
                                      "--width", "3840", "--height", "2160", "--max-depth", "64", "--tile-pixels", "3840"};
    std::string command = shellWords(words);
    CliResult r = runShell("script -qec " + shellQuote(command) + " /dev/null", dir.path);
    ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("\r["), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("100%"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("elapsed "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("ETA "), std::string::npos) << r.out;
}

// One redraw of the bar, as a transcript holds it: "\r[###   ]  12%  elapsed 1.2s  ETA 3.4s\x1b[K".
struct Redraw {
    int percent = 0;
    double elapsed = 0;
    std::string last;     // "ETA 3.4s", "reading back", "encoding", "writing"
    bool erases = false;  // ends with ESC [ K
};

std::vector<Redraw> barRedraws(const std::string& transcript) {
    std::vector<Redraw> redraws;
    for (size_t at = transcript.find("\r["); at != std::string::npos; at = transcript.find("\r[", at + 1)) {
        size_t end = transcript.find_first_of("\r\n", at + 1);
        std::string text = transcript.substr(at + 1, end == std::string::npos ? std::string::npos : end - at - 1);
        Redraw r;
        const std::string erase = "\x1b[K";
        r.erases = text.size() >= erase.size() && text.compare(text.size() - erase.size(), erase.size(), erase) == 0;
        if (r.erases) text.resize(text.size() - erase.size());
        size_t close = text.find("] "), elapsed = text.find("elapsed ");
        if (close == std::string::npos || elapsed == std::string::npos) continue;
        r.percent = std::atoi(text.c_str() + close + 2);
        r.elapsed = std::atof(text.c_str() + elapsed + 8);
        size_t last = text.find("  ", elapsed);
        r.last = last == std::string::npos ? "" : text.substr(last + 2);
        redraws.push_back(r);
    }
    return redraws;
}

// What any bar must show: every redraw erased to the end of the line, never
// going back, the clock redrawn at least every 0.1 s (up to 0.3 s apart in
// the transcript: 0.1 s of display rounding, 0.1 s of scheduling) and steps of
// 1 %. The watcher that reads the kernel's count wakes every 2 ms, but on a
// loaded machine (2 cores shared by ctest -j 2 and the driver's own threads)
// it can miss its turns while a cheap tile runs at 12 ms a percent; CI once
// saw a step of 6 %. What a bar fed only at tile ends would show instead is a
// whole tile's share at a time (25 % for four tiles). So at least three steps
// in four are single percents and none reaches half of `tileShare`.
void expectTruthfulBar(const std::string& transcript, int tileShare) {
    std::vector<Redraw> redraws = barRedraws(transcript);
    ASSERT_GE(redraws.size(), 2u) << transcript;
    EXPECT_EQ(redraws.back().percent, 100) << transcript;
    int steps = 0, singleSteps = 0;
    for (size_t i = 0; i < redraws.size(); ++i) {
        EXPECT_TRUE(redraws[i].erases) << "redraw " << i << " does not erase to the end of the line";
        if (i == 0) continue;
        const int step = redraws[i].percent - redraws[i - 1].percent;
        EXPECT_GE(step, 0) << "the bar went back";
        EXPECT_LT(2 * step, tileShare) << "a step of " << step << " % after " << redraws[i - 1].percent << "%";
        steps += step > 0;
        singleSteps += step == 1;
        EXPECT_LE(redraws[i].elapsed - redraws[i - 1].elapsed, 0.3)
            << "the clock stood still after " << redraws[i - 1].elapsed << " s";
    }
    EXPECT_GE(4 * singleSteps, 3 * steps) << singleSteps << " of " << steps << " steps were 1 %: " << transcript;
}

CliResult renderInTerminal(const TempDir& dir, const std::vector<std::string>& args) {
    std::vector<std::string> words = {raytraceBinary().string(), "render"};
    words.insert(words.end(), args.begin(), args.end());
    words.insert(words.end(), {"-o", "out.png", "--device", defaultDevice().index});
    return runShell("script -qec " + shellQuote(shellWords(words)) + " /dev/null", dir.path);
}

TEST(CliCommands, TerminalBarMovesInStepsOfOnePercentInOneTile) {
    TempDir dir;
    // A budget that takes the whole 4K image in one tile.
    CliResult r = renderInTerminal(dir, {(scenesDir() / "showcase.json").string(), "--width", "3840", "--height",
                                         "2160", "--max-depth", "64", "--tile-pixels", "268435456"});
    ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
    expectTruthfulBar(r.out, 100);  // one tile: the whole image
}

// Four tiles, each far longer than the clock's 0.1 s: the bar still moves by
// at most a percent and the clock keeps running through every tile; after
// the render the bar names what it is doing instead of showing an ETA.
TEST(CliCommands, TerminalBarTellsTheTruthThroughSeveralTilesAndAfterThem) {
    TempDir dir;
    CliResult r = renderInTerminal(
        dir, {(scenesDir() / "mesh_knot.json").string(), "--width", "960", "--height", "544", "--tile-pixels", "130560"});
    ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
    expectTruthfulBar(r.out, 25);  // 960x544 in tiles of 130560 pixels: four
    std::vector<Redraw> redraws = barRedraws(r.out);
    std::vector<std::string> after;  // the fields shown once the bar is full
    for (const Redraw& d : redraws)
        if (d.percent == 100 && (after.empty() || after.back() != d.last)) after.push_back(d.last);
    ASSERT_GE(after.size(), 2u) << r.out;
    EXPECT_EQ(after[after.size() - 2], "encoding") << r.out;
    EXPECT_EQ(after.back(), "writing") << r.out;
    for (const std::string& field : after) EXPECT_NE(field.rfind("ETA", 0), 0u) << "an ETA at 100 %: " << r.out;
}

}  // namespace
}  // namespace rt::test
