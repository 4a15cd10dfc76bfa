#pragma once
// A JSON value of the library as the Python object json.loads makes of the CLI's output (dict,
// list, float, ...): every double round-trips, so it equals what `--json` printed.
#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>

namespace softdrone::python {

inline pybind11::object python_value(const nlohmann::json& value) {
  return pybind11::module_::import("json").attr("loads")(value.dump());
}

}  // namespace softdrone::python
