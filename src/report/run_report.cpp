#include "report/run_report.hpp"

#include <filesystem>

#include "common/error.hpp"
#include "common/durable_file.hpp"
#include "report/c_header.hpp"
#include "report/html_report.hpp"
#include "report/run_view.hpp"
#include "runfolder/calibration_file.hpp"
#include "runfolder/file_names.hpp"

namespace helmcal::report {

void write_run_report(const std::string& run_dir) {
  namespace fs = std::filesystem;
  const RunView view = load_run_view(run_dir);
  const RenderedReport rendered = render_report(view);
  const fs::path dir(run_dir);
  const fs::path figures = dir / "figures";
  std::error_code ec;
  fs::create_directories(figures, ec);
  if (ec) {
    throw JobError("cannot create " + figures.string() + ": " + ec.message() +
                   "; check that the run folder is writable");
  }
  // Figures first: report.html links to them, so when it appears they are already there.
  for (const auto& [name, svg] : rendered.figures) write_file_atomically(figures / name, svg);
  if (view.calibration) {
    CHeaderInfo info;
    if (view.run) {
      info.satellite = view.run->metadata.satellite;
      info.sensor = view.run->metadata.sensor;
    }
    info.source = (dir / runfolder::CalibrationFile::kFileName).string();
    write_file_atomically(dir / "calibration.h",
                          c_header(view.calibration->fit.constants, view.calibration->field_ut, info,
                                   view.calibration->vector ? &*view.calibration->vector : nullptr));
  }
  write_file_atomically(dir / runfolder::kReportFileName, rendered.html);
}

}  // namespace helmcal::report
