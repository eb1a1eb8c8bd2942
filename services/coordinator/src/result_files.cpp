#include "result_files.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <vector>

#include "ragmop/io/text_file.hpp"

namespace ragmop::coordinator {

namespace fs = std::filesystem;

namespace {
// A NUL in the first 4 KiB (a PNG has one in its first 16 bytes): binary, not sent.
bool starts_binary(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::string head(4096, '\0');
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<std::size_t>(std::max<std::streamsize>(0, in.gcount())));
    return head.find('\0') != std::string::npos;
}
}  // namespace

void collect_folder_files(const fs::path& folder, bool recursive, const std::string& id,
                          transport::ControlReply& reply, const ReplyLimits& limits) {
    std::uintmax_t total = 0;
    std::vector<std::string> binary, deferred;
    std::error_code ec;
    auto take = [&](const fs::directory_entry& e) {
        std::error_code fe;
        if (!e.is_regular_file(fe) || e.is_symlink(fe)) return;
        const std::string rel = fs::relative(e.path(), folder, fe).generic_string();
        const std::uintmax_t size = e.file_size(fe);
        if (fe || total + size > limits.reply_bytes) {
            if (!fe && starts_binary(e.path())) binary.push_back(rel);
            else deferred.push_back(rel);  // in parts (or the part request says why not)
            return;
        }
        std::string text;
        try {
            text = read_text_file(e.path());
        } catch (const std::exception&) {
            deferred.push_back(rel);
            return;
        }
        if (text.find('\0') != std::string::npos) {
            binary.push_back(rel);
            return;
        }
        total += text.size();
        reply.file_names.push_back(rel);
        reply.file_contents.push_back(std::move(text));
    };
    if (recursive) {
        for (fs::recursive_directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) take(*it);
    } else {
        for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) take(*it);
    }
    if (reply.file_names.empty() && deferred.empty() && ec) {
        reply.message = "the results folder " + folder.string() + " of '" + id + "' cannot be read: " + ec.message();
        return;
    }
    const std::size_t sent = reply.file_names.size();
    for (auto& rel : deferred) reply.file_names.push_back(std::move(rel));
    reply.ok = true;
    reply.message = std::to_string(sent) + " files from " + folder.string();
    if (!deferred.empty()) reply.message += ", " + std::to_string(deferred.size()) + " more to fetch in parts";
    if (!binary.empty()) {
        reply.message += "; binary, not sent:";
        for (const auto& k : binary) reply.message += " " + k;
    }
}

bool parse_part_request(const std::string& target, PartRequest& out) {
    std::istringstream in(target);
    std::string offset;
    if (!std::getline(in, out.id) || !std::getline(in, out.rel) || !std::getline(in, offset)) return false;
    if (offset.empty() || offset.size() > 19 || offset.find_first_not_of("0123456789") != std::string::npos)
        return false;
    out.offset = std::stoull(offset);
    std::string rest;
    return !std::getline(in, rest);
}

void collect_file_part(const fs::path& folder, bool recursive, const PartRequest& part,
                       transport::ControlReply& reply, const ReplyLimits& limits) {
    // Names come from the network: plain components only, no symbolic link on the way.
    fs::path path = folder;
    std::istringstream parts(part.rel);
    int depth = 0;
    std::error_code ec;
    for (std::string name; std::getline(parts, name, '/');) {
        if (!is_plain_file_name(name)) {
            reply.message = "'" + part.rel + "' is not a file of " + part.id;
            return;
        }
        path /= name;
        ++depth;
        if (fs::is_symlink(path, ec)) {
            reply.message = "'" + part.rel + "' is not a file of " + part.id;
            return;
        }
    }
    if (depth == 0 || (!recursive && depth > 1) || part.rel.back() == '/' || !fs::is_regular_file(path, ec)) {
        reply.message = "'" + part.rel + "' is not a file of " + part.id;
        return;
    }
    std::ifstream in(path, std::ios::binary);
    const std::uintmax_t size = fs::file_size(path, ec);
    if (!in || ec) {
        reply.message = part.rel + " of " + part.id + " cannot be read on the coordinator";
        return;
    }
    std::string bytes;
    if (part.offset < size) {
        bytes.resize(static_cast<std::size_t>(std::min<std::uintmax_t>(std::max<std::uintmax_t>(1, limits.part_bytes), size - part.offset)));
        in.seekg(static_cast<std::streamoff>(part.offset));
        in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
        bytes.resize(static_cast<std::size_t>(std::max<std::streamsize>(0, in.gcount())));
    }
    if (bytes.find('\0') != std::string::npos) {
        reply.message = part.rel + " of " + part.id + " is binary (not sent)";
        return;
    }
    reply.ok = true;
    reply.message = std::to_string(size);
    reply.file_names = {part.rel};
    reply.file_contents = {std::move(bytes)};
}

}  // namespace ragmop::coordinator
