// The library's errors as Python exceptions: bad input (InputError, the CLI's exit 2) is a
// ValueError with the CLI's message ("FILE: FIELD: MESSAGE"); a computation that could not
// finish (ComputationError, exit 1) a RuntimeError.
#include "bindings.hpp"
#include "softdrone/io/input_error.hpp"

namespace softdrone::python {

void bind_errors(py::module_&) {
  py::register_exception_translator([](std::exception_ptr error) {
    try {
      if (error) std::rethrow_exception(error);
    } catch (const InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const ComputationError& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });
}

}  // namespace softdrone::python
