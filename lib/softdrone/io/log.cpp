#include "softdrone/io/log.hpp"

#include <unistd.h>
#include <atomic>
#include <cstdio>

namespace softdrone {
namespace {
std::atomic<bool> g_quiet{false};
}

void log_info(const std::string& message) {
  if (!g_quiet) std::fprintf(stderr, "softdrone: %s\n", message.c_str());
}

void set_log_quiet(bool quiet) {
  g_quiet = quiet;
}

ProgressBar::ProgressBar(std::size_t total, std::string label)
    : m_total(total),
      m_label(std::move(label)),
      m_start(std::chrono::steady_clock::now()),
      m_last_draw(m_start) {}

ProgressBar::~ProgressBar() {
  finish();
}

void ProgressBar::advance(std::size_t count) {
  std::lock_guard<std::mutex> lock(m_mutex);
  m_done += count;
  const auto now = std::chrono::steady_clock::now();
  if (now - m_last_draw > std::chrono::milliseconds(100) || m_done == m_total) {
    m_last_draw = now;
    draw(false);
  }
}

void ProgressBar::finish() {
  std::lock_guard<std::mutex> lock(m_mutex);
  if (m_finished) return;
  m_finished = true;
  draw(true);
}

void ProgressBar::draw(bool final_line) {
  if (g_quiet) return;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count();
  const double fraction =
      m_total ? static_cast<double>(m_done) / static_cast<double>(m_total) : 1.0;
  const double rate = elapsed > 0 ? static_cast<double>(m_done) / elapsed : 0.0;
  const double eta = rate > 0 ? static_cast<double>(m_total - m_done) / rate : 0.0;
  constexpr int width = 30;
  const int filled = static_cast<int>(fraction * width);
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.resize(width, '.');
  const bool tty = ::isatty(STDERR_FILENO);
  if (!tty && !final_line) return;  // logs (not a terminal) get the final line only
  std::fprintf(stderr, "%s%s [%s] %zu/%zu %.1f/s ETA %.0fs%s", tty ? "\r" : "", m_label.c_str(),
               bar.c_str(), m_done, m_total, rate, eta, final_line || !tty ? "\n" : "");
  std::fflush(stderr);
}

}  // namespace softdrone
