#pragma once
// A unique temporary folder for one test (mkdtemp under $TMPDIR, else /tmp), removed with its
// contents when the object goes out of scope. ctest -j runs tests in parallel and two build trees
// may run the suite at once, so no test writes to a fixed path.
#include <stdlib.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

namespace softdrone::test {

class TempDir {
 public:
  explicit TempDir(const std::string& prefix = "softdrone_test") {
    std::string pattern = (std::filesystem::temp_directory_path() / (prefix + "_XXXXXX")).string();
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp " + pattern);
    m_path = pattern;
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(m_path, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return m_path; }
  operator const std::filesystem::path&() const { return m_path; }  // NOLINT: used as a path
  std::filesystem::path operator/(const std::filesystem::path& name) const { return m_path / name; }
  std::string string() const { return m_path.string(); }

 private:
  std::filesystem::path m_path;
};

}  // namespace softdrone::test
