#include "interrupt.hpp"

namespace softdrone::python {

Interruption::Interruption() : m_caller(std::this_thread::get_id()) {}

Interruption::~Interruption() {
  // An exception of the call itself went past raise_if_requested: drop the handler's.
  if (m_type != nullptr) {
    const py::gil_scoped_acquire gil;
    Py_XDECREF(m_type);
    Py_XDECREF(m_value);
    Py_XDECREF(m_traceback);
  }
}

bool Interruption::requested() {
  if (m_requested.load()) return true;
  if (std::this_thread::get_id() != m_caller) return false;
  const py::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() != 0) {
    PyErr_Fetch(&m_type, &m_value, &m_traceback);
    m_requested.store(true);
  }
  return m_requested.load();
}

void Interruption::raise_if_requested() {
  if (!m_requested.load()) return;
  PyErr_Restore(m_type, m_value, m_traceback);
  m_type = m_value = m_traceback = nullptr;
  throw py::error_already_set();
}

}  // namespace softdrone::python
