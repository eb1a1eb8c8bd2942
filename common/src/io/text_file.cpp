#include "ragmop/io/text_file.hpp"

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>
#include <unistd.h>

namespace ragmop {

namespace {

// Unique within the process (threads of a study write side by side) and across
// processes (the pid).
std::filesystem::path temporary_beside(const std::filesystem::path& path) {
    static std::atomic<unsigned long> counter{0};
    return path.parent_path() / ("." + path.filename().string() + ".tmp-" + std::to_string(::getpid()) + "-" +
                                 std::to_string(counter.fetch_add(1)));
}

}  // namespace

std::string read_text_file(const std::filesystem::path& path) {
    std::ifstream f(path, std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

void write_text_file(const std::filesystem::path& path, const std::string& text) {
    const std::filesystem::path tmp = temporary_beside(path);
    std::error_code ec;
    {
        std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
        if (!f) throw OutputError("cannot open " + path.string() + " for writing: " + std::strerror(errno));
        f << text;
        f.flush();
        if (!f) {
            f.close();
            std::filesystem::remove(tmp, ec);
            throw OutputError("writing " + path.string() + " failed (disk full?)");
        }
        f.close();
        if (!f) {
            std::filesystem::remove(tmp, ec);
            throw OutputError("writing " + path.string() + " failed (disk full?)");
        }
    }
    std::filesystem::rename(tmp, path, ec);
    if (ec) {
        std::error_code ignored;
        std::filesystem::remove(tmp, ignored);
        throw OutputError("cannot replace " + path.string() + ": " + ec.message());
    }
}

void ensure_writable_dir(const std::filesystem::path& dir) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw OutputError("cannot create the folder " + dir.string() + ": " + ec.message());
    if (!std::filesystem::is_directory(dir, ec))
        throw OutputError(dir.string() + " is not a folder");
    // access(W_OK) is not enough (a full disk, a read-only mount seen by root): write.
    write_text_file(dir / ".ragmop-write-probe", "probe\n");
    std::filesystem::remove(dir / ".ragmop-write-probe", ec);
}

bool is_plain_file_name(std::string_view name) {
    if (name.empty() || name.size() > 255 || name == "." || name == "..") return false;
    for (const char c : name) {
        const auto u = static_cast<unsigned char>(c);
        if (c == '/' || c == '\\' || u < 0x20 || u == 0x7f) return false;
    }
    return true;
}

}  // namespace ragmop
