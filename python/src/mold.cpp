// export_mold(design, out=...): the two-part casting mold of a finger (`softdrone export-mold`),
// its report as a dict, and its files when OUT is given.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <optional>

#include "bindings.hpp"
#include "json_value.hpp"
#include "softdrone/geometry/study_design.hpp"
#include "softdrone/mold/mold.hpp"

namespace softdrone::python {

void bind_mold(py::module_& m) {
  m.def(
      "export_mold",
      [](const StudyDesign& design, std::optional<std::filesystem::path> out, double wall_m,
         double clearance_m) {
        MoldOptions options;
        options.wall = wall_m;
        options.clearance = clearance_m;
        validate_mold_options(options, design.finger);  // before anything is written
        nlohmann::json report;
        {
          const py::gil_scoped_release release;  // CGAL polls nothing: not interruptible
          const Mold mold = make_mold(design.finger, options);
          report = out ? write_mold(mold, *out) : mold_report(mold);
        }
        return python_value(report);
      },
      py::arg("design"), py::arg("out") = py::none(), py::arg("wall_m") = MoldOptions{}.wall,
      py::arg("clearance_m") = MoldOptions{}.clearance,
      "The mold of DESIGN's finger: its report (dict, as `softdrone export-mold --json`); with "
      "OUT, also mold_<part>.stl (mm, laid flat), assembly.vtu and mold.json written there");
}

}  // namespace softdrone::python
