#include "ragmop/report/progress_display.hpp"

#include <unistd.h>

#include <algorithm>
#include <iostream>
#include <ostream>

#include <fmt/format.h>

namespace ragmop::report {
namespace {
constexpr int bar_width = 24;
constexpr const char* clear_line = "\r\x1b[2K";
}  // namespace

ProgressDisplay::ProgressDisplay(std::ostream& out, std::string payoff_unit, std::optional<bool> interactive)
    : out_(out), unit_(std::move(payoff_unit)) {
    interactive_ = interactive ? *interactive : (&out == &std::cout && isatty(STDOUT_FILENO) == 1);
}

ProgressDisplay::~ProgressDisplay() { finish(); }

std::string ProgressDisplay::status_locked() const {
    std::string bar;
    if (total_ > 0) {
        const int filled = std::clamp(done_ * bar_width / total_, 0, bar_width);
        bar = fmt::format("[{}{}] {:3d}/{:<3d}", std::string(static_cast<std::size_t>(filled), '#'),
                          std::string(static_cast<std::size_t>(bar_width - filled), '.'), done_, total_);
    } else {
        bar = fmt::format("[{}]        ", std::string(bar_width, '.'));
    }
    if (!last_) return fmt::format("iter   -  {:<18s} {}", "starting", bar);
    const std::string of = last_->max_iterations > 0 ? fmt::format(" of {}", last_->max_iterations) : std::string();
    const std::string start = last_->start ? fmt::format("start {}: ", *last_->start) : std::string();
    return start + fmt::format("iter {:3d}{}  {:<18s} {}  payoff {:.6f} {}  worst |psi|/END {:.3e}",
                               last_->iteration + 1, of, "next batch", bar, last_->payoff, unit_,
                               last_->worst_error_in_end);
}

std::string ProgressDisplay::status_line() const {
    std::lock_guard lock(mutex_);
    return status_locked();
}

void ProgressDisplay::redraw_locked() {
    out_ << clear_line << "\x1b[1m" << status_locked() << "\x1b[0m" << std::flush;
    status_shown_ = true;
    last_draw_ = std::chrono::steady_clock::now();
}

void ProgressDisplay::update(const ProgressLine& line) {
    std::lock_guard lock(mutex_);
    if (!interactive_) {
        out_ << format_progress_line(line, unit_) << std::endl;
        return;
    }
    if (status_shown_) out_ << clear_line;
    const bool restoration = line.step_kind.rfind("restoration", 0) == 0;
    out_ << (restoration ? "\x1b[36m" : line.step_kind == "final" ? "\x1b[32m" : "\x1b[33m")
         << format_progress_line(line, unit_);
    const auto now = std::chrono::steady_clock::now();
    if (!base_) {
        base_ = line;
        base_time_ = now;
    } else if (line.step_kind != "final" && line.max_iterations > 0) {
        // Counted from the first line seen: iterations and trajectories since, and the
        // iterations left to NMAX (max_iterations - base iteration - done since).
        const double elapsed = std::chrono::duration<double>(now - base_time_).count();
        if (const auto left = estimate_seconds_left(line.iteration - base_->iteration,
                                                    line.max_iterations - base_->iteration,
                                                    line.trajectories - base_->trajectories, elapsed))
            out_ << "  " << format_time_left(*left);
    }
    out_ << "\x1b[0m\n";
    last_ = line;
    done_ = total_ = 0;
    status_shown_ = false;
    if (line.step_kind != "final") redraw_locked();
    else out_ << std::flush;
}

void ProgressDisplay::batch_progress(int done, int total) {
    std::lock_guard lock(mutex_);
    if (!interactive_) return;
    done_ = done;
    total_ = total;
    // At most ~20 redraws a second, but always the batch's last.
    const auto now = std::chrono::steady_clock::now();
    if (done < total && now - last_draw_ < std::chrono::milliseconds(50)) return;
    redraw_locked();
}

void ProgressDisplay::finish() {
    std::lock_guard lock(mutex_);
    if (interactive_ && status_shown_) out_ << clear_line << std::flush;
    status_shown_ = false;
}

}  // namespace ragmop::report
