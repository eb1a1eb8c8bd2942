#include "ragmop/io/text_file.hpp"

#include <algorithm>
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

std::string read_bounded_file(const std::filesystem::path& path, std::size_t max_bytes, const std::string& what) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
        throw std::runtime_error("cannot read " + path.string() + ": it is a folder");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("cannot read " + path.string() + ": " + std::strerror(errno));
    std::string text;
    constexpr std::size_t kPiece = 1 << 20;
    while (text.size() <= max_bytes) {
        const std::size_t at = text.size();
        text.resize(at + std::min(kPiece, max_bytes + 1 - at));
        in.read(text.data() + at, static_cast<std::streamsize>(text.size() - at));
        text.resize(at + static_cast<std::size_t>(in.gcount()));
        if (in.bad()) throw std::runtime_error("cannot read " + path.string() + ": read error");
        if (!in) break;  // end of file
    }
    if (text.size() > max_bytes)
        throw InputTooLarge(path.string() + ": more than " + std::to_string(max_bytes) + " bytes; at most " +
                            std::to_string(max_bytes) + " bytes (" + what + ") are read");
    return text;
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

std::string plain_folder_name(std::string_view name, std::string_view fallback) {
    std::string clean;
    for (const char c : name.substr(0, 200)) {  // room for a "-<number>" suffix within 255 bytes
        const auto u = static_cast<unsigned char>(c);
        const bool plain = (u >= '0' && u <= '9') || (u >= 'A' && u <= 'Z') || (u >= 'a' && u <= 'z') || c == '-' || c == '_';
        clean += plain ? c : '_';
    }
    return clean.empty() ? std::string(fallback) : clean;
}

std::string markup_escape(const std::string& text) {
    std::string out;
    out.reserve(text.size());
    for (char c : text) {
        switch (c) {
            case '&': out += "&amp;"; break;
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '"': out += "&quot;"; break;
            default: out += c;
        }
    }
    return out;
}

}  // namespace ragmop
