// Inputs that never end (issue 12): devices and directories are refused before
// any read, standard input and FIFOs stop at the first NUL byte, and every
// input stops at $RAYTRACE_MAX_INPUT_BYTES. Each test here would hang or run
// out of memory without those checks.
#include <atomic>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "input_file.h"
#include "scene_loader.h"
#include "scene_test_util.h"

namespace rt {
namespace {

namespace fs = std::filesystem;
using test::errorLoading;

const fs::path kMinimalScene = fs::path(RT_SCENE_CORPUS_DIR) / "good" / "minimal.json";


// Writes `chunk` to fd again and again until the reader closes its end.
void writeForever(int fd, std::string chunk) {
    std::signal(SIGPIPE, SIG_IGN);
    while (::write(fd, chunk.data(), chunk.size()) > 0) {
    }
    ::close(fd);
}

// Points standard input at an endless stream of `chunk` while alive.
class EndlessStdin {
public:
    explicit EndlessStdin(std::string chunk) {
        int fds[2];
        EXPECT_EQ(::pipe(fds), 0);
        saved_ = ::dup(STDIN_FILENO);
        ::dup2(fds[0], STDIN_FILENO);
        ::close(fds[0]);
        writer_ = std::thread(writeForever, fds[1], std::move(chunk));
    }
    ~EndlessStdin() {
        ::dup2(saved_, STDIN_FILENO);  // closes the last read end: the writer sees EPIPE
        ::close(saved_);
        writer_.join();
    }

private:
    int saved_ = -1;
    std::thread writer_;
};

// Sets an environment variable for one test.
class ScopedEnv {
public:
    ScopedEnv(const char* name, const char* value) : name_(name) { ::setenv(name, value, 1); }
    ~ScopedEnv() { ::unsetenv(name_); }

private:
    const char* name_;
};

class ScratchDir : public ::testing::Test {
protected:
    fs::path dir = fs::temp_directory_path() / ("rt_endless_input_test_" + std::to_string(::getpid()));
    void SetUp() override { fs::create_directories(dir); }
    void TearDown() override { fs::remove_all(dir); }

    // A FIFO whose writer sends `chunk` forever.
    fs::path endlessFifo(const std::string& name, std::string chunk) {
        const fs::path fifo = dir / name;
        EXPECT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
        writer_ = std::thread([fifo, chunk = std::move(chunk)] {
            const int fd = ::open(fifo.c_str(), O_WRONLY);
            if (fd >= 0) writeForever(fd, chunk);
        });
        return fifo;
    }
    void joinWriter() {
        if (writer_.joinable()) writer_.join();
    }
    std::string sceneWithMesh(const std::string& meshFile) {
        const fs::path scene = dir / "scene.json";
        std::ofstream(scene) << R"({"camera": {"eye": [0, 0, -5], "look_at": [0, 0, 0]}, "materials": {"m": {}},
                                    "objects": [{"type": "mesh", "file": ")"
                             << meshFile << R"(", "material": "m"}]})";
        return errorLoading(scene);
    }

    std::thread writer_;
};

TEST(EndlessInput, CharacterDeviceSceneIsRefusedBeforeReading) {
    EXPECT_EQ(errorLoading("/dev/zero"), "/dev/zero: is a character device; expected a scene file (.json)");
}

TEST(EndlessInput, StandardInputStopsAtTheFirstNulByte) {
    const EndlessStdin zeros(std::string(1 << 16, '\0'));
    EXPECT_EQ(errorLoading("-"), "<stdin>: 1:1: NUL byte; scene files must be UTF-8 JSON text");
}

TEST(EndlessInput, NulByteIsReportedWhereItIs) {
    const EndlessStdin zeros(std::string("{\n  \"camera\"") + std::string(1 << 16, '\0'));
    EXPECT_EQ(errorLoading("-"), "<stdin>: 2:11: NUL byte; scene files must be UTF-8 JSON text");
}

TEST(EndlessInput, StandardInputStopsAtTheSizeLimit) {
    const ScopedEnv limit(kMaxInputBytesVariable, "100000");
    const EndlessStdin spaces(std::string(1 << 16, ' '));
    EXPECT_EQ(errorLoading("-"), "<stdin>: is larger than the input limit of 100000 bytes (set "
                                 "$RAYTRACE_MAX_INPUT_BYTES to change it)");
}

TEST(EndlessInput, RegularFileAboveTheLimitIsRefusedBeforeReading) {
    const ScopedEnv limit(kMaxInputBytesVariable, "10");
    const std::string error = errorLoading(kMinimalScene);
    EXPECT_EQ(error, kMinimalScene.string() + ": is " + std::to_string(fs::file_size(kMinimalScene)) +
                         " bytes, larger than the input limit of 10 bytes (set $RAYTRACE_MAX_INPUT_BYTES to change it)");
}

TEST(EndlessInput, RegularFileAtTheLimitLoads) {
    const std::string size = std::to_string(fs::file_size(kMinimalScene));
    const ScopedEnv limit(kMaxInputBytesVariable, size.c_str());
    EXPECT_NO_THROW(loadSceneFile(kMinimalScene));
}

TEST(EndlessInput, MalformedLimitIsNamed) {
    for (const char* value : {"", "0", "-5", "12k", "99999999999999999999999"}) {
        const ScopedEnv limit(kMaxInputBytesVariable, value);
        EXPECT_EQ(errorLoading(kMinimalScene), kMinimalScene.string() + ": $RAYTRACE_MAX_INPUT_BYTES is \"" + value +
                                                   "\"; expected a positive whole number of bytes");
    }
}

TEST_F(ScratchDir, FifoSceneStopsAtTheFirstNulByte) {
    const fs::path fifo = endlessFifo("zeros.json", std::string(1 << 16, '\0'));
    EXPECT_EQ(errorLoading(fifo), fifo.string() + ": 1:1: NUL byte; scene files must be UTF-8 JSON text");
    joinWriter();
}

TEST_F(ScratchDir, FifoSceneWithAFiniteSceneLoads) {
    const fs::path fifo = dir / "scene.json";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    std::thread writer([&] { std::ofstream(fifo) << std::ifstream(kMinimalScene).rdbuf(); });
    const LoadedScene loaded = loadSceneFile(fifo);
    writer.join();
    EXPECT_EQ(loaded.scene.spheres.size(), 1u);
}

TEST_F(ScratchDir, CharacterDeviceMeshIsRefusedBeforeReading) {
    allowReadsUnder({"/dev"});  // else refused sooner, as outside the scene's folder
    const struct ResetAllowance {
        ~ResetAllowance() { allowReadsUnder({}); }
    } reset;
    EXPECT_EQ(sceneWithMesh("/dev/zero"), (dir / "scene.json").string() +
                                              ": objects[0].file: /dev/zero: is a character device; expected an .obj file");
}

TEST_F(ScratchDir, DirectoryMeshIsRefused) {
    fs::create_directories(dir / "mesh.obj");
    EXPECT_EQ(sceneWithMesh("mesh.obj"),
              (dir / "scene.json").string() + ": objects[0].file: mesh.obj: is a directory; expected an .obj file");
}

TEST_F(ScratchDir, FifoMeshStopsAtTheFirstNulByte) {
    endlessFifo("zeros.obj", "v 0 0 0\n" + std::string(1 << 16, '\0'));
    EXPECT_EQ(sceneWithMesh("zeros.obj"),
              (dir / "scene.json").string() + ": objects[0].file: zeros.obj:2: NUL byte; an OBJ file is text");
    joinWriter();
}

TEST_F(ScratchDir, MeshAboveTheLimitIsRefused) {
    const ScopedEnv limit(kMaxInputBytesVariable, "400");  // above the scene, below the mesh
    std::ofstream(dir / "pad.obj") << std::string(500, '#');
    EXPECT_EQ(sceneWithMesh("pad.obj"), (dir / "scene.json").string() +
                                            ": objects[0].file: pad.obj: is 500 bytes, larger than the input limit of "
                                            "400 bytes (set $RAYTRACE_MAX_INPUT_BYTES to change it)");
}

// The high-water mark of this process's resident memory, in bytes.
long peakResidentBytes() {
    struct rusage usage{};
    ::getrusage(RUSAGE_SELF, &usage);
    return usage.ru_maxrss * 1024L;
}

// A sparse file: `head`, then zeros up to 2 GiB, which occupy no disk.
fs::path sparseFile(const fs::path& path, const std::string& head) {
    std::ofstream(path) << head;
    fs::resize_file(path, std::uintmax_t(2) << 30);
    return path;
}

constexpr long kOneReadBudget = 256L << 20;  // far above one chunk, far below the file

// 31cd6c6 read (and zero-filled) the whole 2 GiB buffer before looking for a NUL.
TEST_F(ScratchDir, SparseSceneStopsAtTheFirstNulByteWithoutReadingItWhole) {
    const fs::path scene = sparseFile(dir / "sparse.json", "{\n");
    const long before = peakResidentBytes();
    EXPECT_EQ(errorLoading(scene), scene.string() + ": 2:1: NUL byte; scene files must be UTF-8 JSON text");
    EXPECT_LT(peakResidentBytes() - before, kOneReadBudget);
}

TEST_F(ScratchDir, SparseMeshStopsAtTheFirstNulByteWithoutReadingItWhole) {
    sparseFile(dir / "sparse.obj", "v 0 0 0\n");
    const long before = peakResidentBytes();
    EXPECT_EQ(sceneWithMesh("sparse.obj"),
              (dir / "scene.json").string() + ": objects[0].file: sparse.obj:2: NUL byte; an OBJ file is text");
    EXPECT_LT(peakResidentBytes() - before, kOneReadBudget);
}

}  // namespace
}  // namespace rt
