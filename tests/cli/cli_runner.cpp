#include "cli_runner.h"

#include <cctype>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

#include <sys/wait.h>

#include <OpenImageIO/imageio.h>

namespace rt::test {
namespace {

std::string readAll(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream os;
    os << in.rdbuf();
    return os.str();
}

}  // namespace

std::filesystem::path raytraceBinary() { return RT_CLI_BINARY; }
std::filesystem::path scenesDir() { return RT_SCENES_DIR; }

const ListedDevice& defaultDevice() {
    static const ListedDevice chosen = [] {
        // Its own directory: runShell's output files in a shared one (such as
        // /tmp) were overwritten and removed by other test processes running
        // at the same time, which failed a device test now and then under -j2.
        TempDir dir;
        CliResult r = runRaytrace({"devices"}, dir.path);
        std::istringstream lines(r.out);
        ListedDevice current;
        for (std::string line; std::getline(lines, line);) {
            size_t colon = line.find(": ");
            if (!line.empty() && std::isdigit(static_cast<unsigned char>(line[0])) && colon != std::string::npos)
                current = {line.substr(0, colon), line.substr(colon + 2), ""};
            else if (line.rfind("   type:", 0) == 0)
                current.type = line.substr(line.find_first_not_of(' ', 8));
            else if (line.rfind("   usable:", 0) == 0 && line.find("(default)") != std::string::npos)
                return current;
        }
        throw std::runtime_error("`raytrace devices` marks no device as the default:\n" + r.out + r.err);
    }();
    return chosen;
}

std::string shellQuote(const std::string& arg) {
    std::string quoted = "'";
    for (char c : arg) {
        if (c == '\'') quoted += "'\\''";
        else quoted += c;
    }
    quoted += '\'';
    return quoted;
}

std::string shellWords(const std::vector<std::string>& words) {
    // Appends rather than operator+ chains, which trip GCC 12's false -Wrestrict (GCC bug 105329).
    std::string line;
    for (const std::string& w : words) {
        if (!line.empty()) line += ' ';
        line += shellQuote(w);
    }
    return line;
}

CliResult runShell(const std::string& command, const std::filesystem::path& dir) {
    std::filesystem::path outFile = dir / ".cli_stdout", errFile = dir / ".cli_stderr";
    // Appends rather than operator+ chains, which trip GCC 12's false -Wrestrict (GCC bug 105329).
    std::string line = "cd ";
    line += shellQuote(dir.string());
    line += " && ( ";
    line += command;
    line += " ) >";
    line += shellQuote(outFile.string());
    line += " 2>";
    line += shellQuote(errFile.string());
    int status = std::system(line.c_str());
    CliResult r;
    r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = readAll(outFile);
    r.err = readAll(errFile);
    std::filesystem::remove(outFile);
    std::filesystem::remove(errFile);
    return r;
}

CliResult runRaytrace(const std::vector<std::string>& args, const std::filesystem::path& dir,
                      const std::string& prefix, const std::filesystem::path& stdinFile) {
    std::vector<std::string> words = {raytraceBinary().string()};
    words.insert(words.end(), args.begin(), args.end());
    std::string command = prefix;
    command += ' ';
    command += shellWords(words);
    if (!stdinFile.empty()) {
        command += " <";
        command += shellQuote(stdinFile.string());
    }
    return runShell(command, dir);
}

TempDir::TempDir() {
    std::random_device rd;
    path = std::filesystem::temp_directory_path() / ("raytrace_cli_" + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(path);
}

TempDir::~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
}

void writeText(const std::filesystem::path& path, const std::string& text) {
    std::ofstream out(path);
    out << text;
    if (!out) throw std::runtime_error(path.string() + ": cannot write");
}

int ReadImage::channel(const std::string& name) const {
    for (size_t i = 0; i < channels.size(); ++i)
        if (channels[i] == name) return int(i);
    return -1;
}

float ReadImage::at(int x, int y, const std::string& name) const {
    int c = channel(name);
    if (c < 0) throw std::runtime_error("no channel " + name);
    return values[(size_t(y) * size_t(width) + size_t(x)) * channels.size() + size_t(c)];
}

ReadImage readImage(const std::filesystem::path& path) {
    auto in = OIIO::ImageInput::open(path.string());
    if (!in) throw std::runtime_error(path.string() + ": " + OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    ReadImage img;
    img.width = spec.width;
    img.height = spec.height;
    img.channels = spec.channelnames;
    for (int c = 0; c < spec.nchannels; ++c) img.formats.push_back(spec.channelformat(c).c_str());
    img.software = spec.get_string_attribute("Software");
    img.description = spec.get_string_attribute("ImageDescription");
    img.values.resize(size_t(spec.width) * spec.height * spec.nchannels);
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, img.values.data()))
        throw std::runtime_error(path.string() + ": " + in->geterror());
    in->close();
    return img;
}

}  // namespace rt::test
