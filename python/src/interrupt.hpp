#pragma once
// Long library calls from Python: run with the GIL released, and stopped by Ctrl-C. The library
// polls a cancel hook (NewtonOptions::cancel before every Newton iteration, FemReachOptions::
// cancelled before every equilibrium); on the thread that started the call the hook takes the
// GIL for a moment and lets Python handle its pending signals (PyErr_CheckSignals), on the
// library's worker threads it only reads the flag. After the call returns, the exception the
// signal handler raised (KeyboardInterrupt for SIGINT) is raised in Python.
#include <pybind11/pybind11.h>

#include <atomic>
#include <functional>
#include <thread>

namespace softdrone::python {

namespace py = pybind11;

class Interruption {
 public:
  Interruption();  // on the calling thread, with the GIL held
  Interruption(const Interruption&) = delete;
  Interruption& operator=(const Interruption&) = delete;
  ~Interruption();

  // True once a signal handler raised; may be called from any thread, without the GIL.
  bool requested();
  // A hook for the library's cancel options; valid while this object lives.
  std::function<bool()> hook() {
    return [this] { return requested(); };
  }
  // With the GIL held: throws the handler's exception if one was raised.
  void raise_if_requested();

 private:
  std::thread::id m_caller;
  std::atomic<bool> m_requested{false};
  PyObject *m_type = nullptr, *m_value = nullptr, *m_traceback = nullptr;
};

// Runs CALL(hook) with the GIL released and raises what a signal handler raised meanwhile (the
// call's result, or the error the cancelled call threw, is then dropped). CALL receives the
// cancel hook to put into the library's options.
template <typename Call>
auto run_interruptible(Call&& call) {
  Interruption interruption;
  try {
    auto result = [&] {
      const py::gil_scoped_release release;
      return call(interruption.hook());
    }();
    interruption.raise_if_requested();
    return result;
  } catch (const py::error_already_set&) {
    throw;
  } catch (...) {
    interruption.raise_if_requested();
    throw;
  }
}

}  // namespace softdrone::python
