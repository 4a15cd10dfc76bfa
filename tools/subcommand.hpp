#pragma once
// Each tools/<name>.cpp defines one subcommand and registers it with a static Registrar;
// main.cpp builds the CLI11 app from the registry. Subcommands only parse, call the
// library and print (docs/architecture.md).
#include <CLI/CLI.hpp>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace softdrone::cli {

// The action runs after parsing and returns the exit code (0 success, 1 computation failed).
using Action = std::function<int()>;
// SETUP adds options to the subcommand and returns the action that uses them.
using Setup = std::function<Action(CLI::App& subcommand)>;

struct Subcommand {
  std::string name;
  std::string description;
  Setup setup;
};

std::vector<Subcommand>& registry();

struct Registrar {
  Registrar(std::string name, std::string description, Setup setup);
};

// Prints exactly one JSON object on stdout (the --json contract).
void print_json(const nlohmann::json& object);

// Parses "X,Y,Z" into three numbers; throws InputError naming OPTION otherwise.
std::array<double, 3> parse_triple(const std::string& option, const std::string& text);

}  // namespace softdrone::cli
