// The files of a case or study folder sent to `ragmop fetch` and `submit --wait --out`
// (ControlRequest "files" and "file-part"). One "files" reply carries at most
// ReplyLimits::reply_bytes of contents; the files that do not fit (and any it could not read) are
// named after the sent ones in file_names with no entry in file_contents, and the
// client asks for each with "file-part" requests of at most ReplyLimits::part_bytes each, so every
// file reaches it however large the study. Binary files (the PNG copies of the study
// plots) are left out, named in the message: the SVGs and report.html carry the same
// plots.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "ragmop/transport/messages.hpp"

namespace ragmop::coordinator {

inline constexpr std::uintmax_t kMaxReplyBytes = 48u << 20;
inline constexpr std::uintmax_t kPartBytes = 16u << 20;

// The two bounds (the coordinator's --test-reply-limit lowers both, so a test fetches
// the demo's files in many parts).
struct ReplyLimits {
    std::uintmax_t reply_bytes = kMaxReplyBytes;
    std::uintmax_t part_bytes = kPartBytes;
};

// The folder's files into reply (recursive: with its member folders). ok = false with
// a message when the folder cannot be read.
void collect_folder_files(const std::filesystem::path& folder, bool recursive, const std::string& id,
                          transport::ControlReply& reply, const ReplyLimits& limits = {});

// "file-part": target "ID\nREL\nOFFSET" (REL relative to the id's folder, as the "files"
// reply named it).
struct PartRequest {
    std::string id, rel;
    std::uintmax_t offset = 0;
};
// false when the target is not of that form.
bool parse_part_request(const std::string& target, PartRequest& out);

// Bytes [offset, offset + part_bytes) of folder/rel: file_names {rel}, file_contents
// {the bytes}, message the file's size in bytes. REL must be a path of plain names to a
// regular file (no symbolic link on the way) inside folder, and with recursive false
// a direct child; anything else is refused (ok = false, message why).
void collect_file_part(const std::filesystem::path& folder, bool recursive, const PartRequest& part,
                       transport::ControlReply& reply, const ReplyLimits& limits = {});

}  // namespace ragmop::coordinator
