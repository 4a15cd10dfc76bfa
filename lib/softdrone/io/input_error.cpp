#include "softdrone/io/input_error.hpp"

namespace softdrone {
namespace {
std::string compose(const std::filesystem::path& file, const std::string& field,
                    const std::string& message) {
  std::string text;
  if (!file.empty()) text += file.string() + ": ";
  if (!field.empty()) text += field + ": ";
  return text + message;
}
}  // namespace

InputError::InputError(const std::filesystem::path& file, const std::string& field,
                       const std::string& message)
    : std::runtime_error(compose(file, field, message)), m_file(file.string()), m_field(field) {}

InputError::InputError(const std::string& message) : std::runtime_error(message) {}

InputError unknown_name_error(const std::string& field, const std::string& kind,
                              const std::string& name, const std::vector<std::string>& allowed) {
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  return InputError("", field, "unknown " + kind + " '" + name + "' (allowed: " + list + ")");
}

}  // namespace softdrone
