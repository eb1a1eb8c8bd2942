#include "ragmop/report/study_progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <iostream>
#include <ostream>

#include <fmt/format.h>

namespace ragmop::report {

namespace {
constexpr const char* clear_line = "\r\x1b[2K";
}  // namespace

StudyProgressDisplay::StudyProgressDisplay(std::ostream& out, std::vector<std::string> case_ids,
                                           std::string payoff_unit, std::optional<bool> interactive)
    : out_(out), unit_(std::move(payoff_unit)) {
    for (auto& id : case_ids) {
        id_width_ = std::max(id_width_, id.size());
        rows_.push_back({std::move(id), "waiting", std::nullopt});
    }
    interactive_ = interactive ? *interactive : (&out == &std::cout && isatty(STDOUT_FILENO) == 1);
    if (rows_.size() > kMaxLiveLines) interactive_ = false;
}

StudyProgressDisplay::~StudyProgressDisplay() { finish(); }

StudyProgressDisplay::Row* StudyProgressDisplay::row(const std::string& case_id) {
    for (auto& r : rows_)
        if (r.id == case_id) return &r;
    return nullptr;
}

std::string StudyProgressDisplay::line_locked(const Row& r) const {
    std::string text = fmt::format("{:<{}}  {:<14s}", r.id, id_width_, r.state);
    if (r.last) {
        const ProgressLine& p = *r.last;
        text += p.max_iterations > 0 ? fmt::format("  iter {:3d} of {:<3d}", p.iteration, p.max_iterations)
                                     : fmt::format("  iter {:3d}", p.iteration);
        text += fmt::format("  payoff {:.6f} {}  worst |psi|/END {:.3e}  trajectories {}", p.payoff, unit_,
                            p.worst_error_in_end, p.trajectories);
    }
    return text;
}

std::string StudyProgressDisplay::line(const std::string& case_id) const {
    std::lock_guard lock(mutex_);
    for (const auto& r : rows_)
        if (r.id == case_id) return line_locked(r);
    return "";
}

void StudyProgressDisplay::redraw_locked(bool force) {
    if (!interactive_ || finished_) return;
    const auto now = std::chrono::steady_clock::now();
    if (!force && drawn_ && now - last_draw_ < std::chrono::milliseconds(100)) return;
    if (drawn_) out_ << "\x1b[" << rows_.size() << "A";  // back to the first case's line
    for (const auto& r : rows_) out_ << clear_line << line_locked(r) << "\n";
    out_ << std::flush;
    drawn_ = true;
    last_draw_ = now;
}

void StudyProgressDisplay::started(const std::string& case_id, bool warm) {
    std::lock_guard lock(mutex_);
    Row* r = row(case_id);
    if (!r) return;
    r->state = warm ? "warm start" : "running";
    if (!interactive_) out_ << case_id << "  started" << (warm ? " (warm start)" : "") << std::endl;
    redraw_locked(true);
}

void StudyProgressDisplay::progress(const std::string& case_id, const ProgressLine& line) {
    std::lock_guard lock(mutex_);
    Row* r = row(case_id);
    if (!r) return;
    r->last = line;
    redraw_locked(false);
}

void StudyProgressDisplay::finished(const std::string& case_id, const std::string& status) {
    std::lock_guard lock(mutex_);
    Row* r = row(case_id);
    if (!r) return;
    r->state = status;
    redraw_locked(true);  // off a terminal the study's log has the case's end line
}

void StudyProgressDisplay::finish() {
    std::lock_guard lock(mutex_);
    redraw_locked(true);
    finished_ = true;
}

}  // namespace ragmop::report
