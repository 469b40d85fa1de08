// hhv.InputError (a ValueError: what the command layer exits 2 for) and hhv.InfeasibleError (a
// RuntimeError: exit 3), carrying the library's one-line messages in the package's terms.
#include "core/error.hpp"
#include "python/bindings.hpp"

namespace hhv::python {

void bind_errors(py::module_& m) {
  // Held for the interpreter's lifetime, never destroyed (a static's destructor would run after the
  // interpreter is gone).
  static auto* input_error = new py::exception<InputError>(m, "InputError", PyExc_ValueError);
  static auto* infeasible_error = new py::exception<InfeasibleError>(m, "InfeasibleError", PyExc_RuntimeError);
  input_error->attr("__doc__") =
      "Bad input: a file, a key, an option value. The message names the file and line or the key, the value "
      "and the rule broken (the cases `hhv` exits 2 for).";
  infeasible_error->attr("__doc__") =
      "No control sequence meets the constraints, or a run cannot follow its cycle; the message names the "
      "step (the cases `hhv` exits 3 for).";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      (*input_error)(in_python_terms(e.what()).c_str());
    } catch (const InfeasibleError& e) {
      (*infeasible_error)(e.what());
    }
  });
}

}  // namespace hhv::python
