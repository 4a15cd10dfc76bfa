#pragma once
// Logs and progress go to stderr; stdout is reserved for --json output (docs/architecture.md).
#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>

namespace softdrone {

// Prints "softdrone: MESSAGE" to stderr unless logging is quiet.
void log_info(const std::string& message);
void set_log_quiet(bool quiet);

// A thread-safe progress bar on stderr with rate and ETA, redrawn at most 10 times a second.
class ProgressBar {
 public:
  ProgressBar(std::size_t total, std::string label);
  ~ProgressBar();
  void advance(std::size_t count = 1);  // thread-safe
  void finish();

 private:
  void draw(bool final_line);
  std::size_t m_total;
  std::size_t m_done = 0;
  std::string m_label;
  std::chrono::steady_clock::time_point m_start;
  std::chrono::steady_clock::time_point m_last_draw;
  bool m_finished = false;
  std::mutex m_mutex;
};

}  // namespace softdrone
