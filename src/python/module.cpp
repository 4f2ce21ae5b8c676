// marblebot._marblebot: the compiled part of `import marblebot` (src/python/marblebot/ is the
// Python part). Bad input (InputError) becomes ValueError, a failure at run time (RunError,
// InternalError) RuntimeError, each with the library's one-line message.
#include <pybind11/pybind11.h>

#include "env_core.h"
#include "marblebot/core/error.h"

#ifndef MARBLEBOT_VERSION
#define MARBLEBOT_VERSION "unknown"
#endif
#ifndef MARBLEBOT_SOURCE_DIR
#define MARBLEBOT_SOURCE_DIR ""
#endif

PYBIND11_MODULE(_marblebot, m) {
  namespace py = pybind11;
  m.doc() = "marblebot's C++ core (Env, VectorEnv, the robot stack); use `import marblebot`";
  m.attr("__version__") = MARBLEBOT_VERSION;
  m.attr("SOURCE_DIR") = MARBLEBOT_SOURCE_DIR;
  py::register_exception_translator([](std::exception_ptr error) {
    try {
      if (error) std::rethrow_exception(error);
    } catch (const marblebot::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const marblebot::RunError& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    } catch (const marblebot::InternalError& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });
  marblebot::python::bindEnv(m);
  marblebot::python::bindVectorEnv(m);
  marblebot::python::bindStack(m);
}
