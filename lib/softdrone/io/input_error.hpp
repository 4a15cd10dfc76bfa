#pragma once
// Error types that map onto the command-line exit codes of docs/architecture.md:
// InputError -> exit 2 (bad input or usage), ComputationError -> exit 1.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace softdrone {

// Bad input: the message names the file, the field and the allowed range.
class InputError : public std::runtime_error {
 public:
  // what() reads "FILE: FIELD: MESSAGE" (file or field omitted when empty).
  InputError(const std::filesystem::path& file, const std::string& field,
             const std::string& message);
  explicit InputError(const std::string& message);

  const std::string& file() const { return m_file; }
  const std::string& field() const { return m_field; }

 private:
  std::string m_file;
  std::string m_field;
};

// "FIELD: unknown KIND 'NAME' (allowed: A, B, ...)", for name parsers that do not know the file.
InputError unknown_name_error(const std::string& field, const std::string& kind,
                              const std::string& name, const std::vector<std::string>& allowed);

// A computation that could not finish (for example a mesher that failed).
class ComputationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace softdrone
