#pragma once
// Files are written under a temporary name in the same folder and renamed when complete,
// so an interrupted run never leaves a truncated result (docs/architecture.md).
#include <filesystem>
#include <functional>
#include <string>

namespace softdrone {

// Calls WRITE with a temporary path next to TARGET, then renames it onto TARGET.
// The temporary file is removed if WRITE throws. Creates TARGET's folder if needed.
void write_atomically(const std::filesystem::path& target,
                      const std::function<void(const std::filesystem::path& temporary)>& write);

// Writes TEXT to TARGET atomically.
void write_text_atomically(const std::filesystem::path& target, const std::string& text);

}  // namespace softdrone
