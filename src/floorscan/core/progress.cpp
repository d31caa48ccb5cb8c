#include "floorscan/core/progress.h"

#include <unistd.h>

#include <cstdio>

#include "floorscan/core/log.h"

namespace floorscan {

Progress::Progress(std::string label, std::uint64_t total)
    : label_(std::move(label)),
      total_(total),
      enabled_(isatty(STDERR_FILENO) && log::level() != log::Level::kQuiet && total > 0),
      last_(std::chrono::steady_clock::now()) {}

Progress::~Progress() { finish(); }

void Progress::update(std::uint64_t done) {
    if (!enabled_) return;
    auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    draw(done);
}

void Progress::finish() {
    if (!enabled_ || !drawn_) return;
    draw(total_);
    std::fputc('\n', stderr);
    drawn_ = false;
    enabled_ = false;
}

void Progress::draw(std::uint64_t done) {
    constexpr int kWidth = 30;
    double fraction = total_ ? static_cast<double>(done) / static_cast<double>(total_) : 1.0;
    if (fraction > 1.0) fraction = 1.0;
    int filled = static_cast<int>(fraction * kWidth);
    std::string bar(static_cast<size_t>(filled), '#');
    bar.append(static_cast<size_t>(kWidth - filled), '.');
    std::fprintf(stderr, "\r%-16s [%s] %3d%%", label_.c_str(), bar.c_str(),
                 static_cast<int>(fraction * 100.0));
    std::fflush(stderr);
    drawn_ = true;
}

}  // namespace floorscan
