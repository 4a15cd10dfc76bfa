// The softdrone command-line program. Exit codes (docs/architecture.md): 0 success, 1 the
// computation failed or an internal error, 2 bad input or usage (InputError, CLI11 parse errors).
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <map>

#include "softdrone/io/input_error.hpp"
#include "subcommand.hpp"

namespace softdrone::cli {

std::vector<Subcommand>& registry() {
  static std::vector<Subcommand> commands;
  return commands;
}

Registrar::Registrar(std::string name, std::string description, Setup setup) {
  registry().push_back({std::move(name), std::move(description), std::move(setup)});
}

void print_json(const nlohmann::json& object) {
  std::cout << object.dump(2) << std::endl;
}

std::array<double, 3> parse_triple(const std::string& option, const std::string& text) {
  std::array<double, 3> out{};
  std::size_t start = 0;
  for (int i = 0; i < 3; ++i) {
    const std::size_t end = text.find(',', start);
    const std::string part =
        text.substr(start, end == std::string::npos ? std::string::npos : end - start);
    try {
      std::size_t used = 0;
      out[static_cast<std::size_t>(i)] = std::stod(part, &used);
      if (used != part.size()) throw std::invalid_argument(part);
    } catch (const std::exception&) {
      throw InputError("", option,
                       "expected three comma-separated numbers X,Y,Z, got \"" + text + "\"");
    }
    if ((i < 2) != (end != std::string::npos)) {
      throw InputError("", option,
                       "expected three comma-separated numbers X,Y,Z, got \"" + text + "\"");
    }
    start = end + 1;
  }
  return out;
}

namespace {

// Prints the exception being handled and returns its exit code.
int report_exception() {
  const auto fail = [](const char* kind, const char* what, int code) {
    std::cerr << "softdrone: " << kind << ": " << what << std::endl;
    return code;
  };
  try {
    throw;
  } catch (const InputError& e) {
    return fail("bad input", e.what(), 2);
  } catch (const ComputationError& e) {
    return fail("computation failed", e.what(), 1);
  } catch (const std::filesystem::filesystem_error& e) {  // a result that cannot be written
    return fail("computation failed", e.what(), 1);
  } catch (const std::bad_alloc&) {
    return fail("computation failed", "out of memory", 1);
  } catch (const std::exception& e) {  // a broken invariant, never the user's input
    return fail("internal error", e.what(), 1);
  } catch (...) {
    return fail("internal error", "unknown exception", 1);
  }
}

}  // namespace

}  // namespace softdrone::cli

int main(int argc, char** argv) {
  using namespace softdrone;
  CLI::App app{"softdrone: design and analysis of soft aerial manipulators"};
  app.set_version_flag("--version", std::string("softdrone ") + SOFTDRONE_VERSION);
  app.require_subcommand(1);

  auto& commands = cli::registry();
  std::sort(commands.begin(), commands.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  std::map<const CLI::App*, cli::Action> actions;
  for (const auto& command : commands) {
    CLI::App* sub = app.add_subcommand(command.name, command.description);
    actions[sub] = command.setup(*sub);
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);  // --help, --version
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  } catch (...) {
    return cli::report_exception();
  }

  for (const auto& [sub, action] : actions) {
    if (!sub->parsed()) continue;
    try {
      return action();
    } catch (...) {
      return cli::report_exception();
    }
  }
  return 2;
}
