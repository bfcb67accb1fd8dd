// occloop.run_openloop and occloop.run_closedloop: an experiment (as `occloop openloop` /
// `occloop closedloop` run it) into a results folder, returning its summary rows; occloop.report:
// the results browser's site over results folders.

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "core/formats/file_io.hpp"
#include "python/src/bindings.hpp"
#include "python/src/convert.hpp"
#include "sim/closedloop/closed_loop_experiment.hpp"
#include "sim/openloop/openloop_experiment.hpp"
#include "sim/openloop/openloop_summary.hpp"
#include "sim/report/report_site.hpp"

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
  m.def("run_closedloop", [](const std::filesystem::path& config, const std::filesystem::path& out,
                             const std::string& scenario, const std::string& row, const std::filesystem::path& dataroot) {
    ClosedLoopSelection selection;
    selection.scenario = scenario;
    selection.row = row;
    selection.dataroot = dataroot;
    {
      py::gil_scoped_release release;  // planners written in Python take it back per plan
      if (dataroot.empty()) {
        runClosedLoop(config, out, selection);
      } else {
        runClosedLoopOnLogs(config, out, selection);
      }
    }
    return py::module_::import("json").attr("loads")(readFileText(out / "summary.json"));
  }, py::arg("config"), py::arg("out"), py::arg("scenario") = "", py::arg("row") = "", py::arg("dataroot") = "",
        "Runs a closed-loop experiment file (as `occloop closedloop --config`; with dataroot, on its logs) into `out` "
        "(resuming what is there), optionally one scenario file and / or one row, and returns summary.json's rows. "
        "Episode lines: occloop.read_results(out).");
  m.def("report", [](const std::vector<std::filesystem::path>& dirs, const std::filesystem::path& out, bool diff,
                     const std::string& title) {
    report::ReportOptions o{dirs, out, diff, title};
    report::ReportSummary s;
    {
      py::gil_scoped_release release;
      s = report::writeReportSite(o);
    }
    return s.index;
  }, py::arg("dirs"), py::arg("out"), py::arg("diff") = false, py::arg("title") = "OccLoop results",
        "Writes the results browser's static site over results folders into `out` (as `occloop report`; diff=True "
        "with two folders of one experiment adds diff.html) and returns the path of its index.html.");
}

}  // namespace occloop::python
