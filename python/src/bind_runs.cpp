// occloop.run_openloop: an open-loop experiment (the rows of `occloop openloop`) into a results
// folder, returning its summary rows.

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "python/src/bindings.hpp"
#include "python/src/convert.hpp"
#include "sim/openloop/openloop_experiment.hpp"
#include "sim/openloop/openloop_summary.hpp"

namespace occloop::python {

void bindRuns(py::module_& m) {
  m.def("run_openloop", [](const py::handle& config, const std::filesystem::path& dataroot, const std::filesystem::path& out) {
    const OpenLoopConfig cfg = configFromPython<OpenLoopConfig>(config, "run_openloop(config)");
    nlohmann::ordered_json summary;
    {
      py::gil_scoped_release release;
      summary = summaryJson(runOpenLoop(cfg, dataroot, out));
    }
    return pythonFromJson(summary);
  }, py::arg("config"), py::arg("dataroot"), py::arg("out"),
        "Runs an open-loop experiment (a config dict or a YAML file's path, as `occloop openloop --config`) on a "
        "dataroot into `out` (resuming what is there) and returns summary.json's rows.");
}

}  // namespace occloop::python
