#include "report/run_report.hpp"

#include <filesystem>

#include "common/error.hpp"
#include "common/durable_file.hpp"
#include "report/alignment_header.hpp"
#include "report/c_header.hpp"
#include "report/html_report.hpp"
#include "report/run_view.hpp"
#include "runfolder/calibration_file.hpp"
#include "runfolder/file_names.hpp"

namespace helmcal::report {

namespace {

namespace fs = std::filesystem;

// calibration.h beside the calibration.json it is made from, in `folder`.
void write_c_header(const fs::path& folder, const calibration::CalibrationReport& calibration, CHeaderInfo info) {
  info.source = (folder / runfolder::CalibrationFile::kFileName).string();
  write_file_atomically(folder / runfolder::kCHeaderFileName,
                        c_header(calibration.fit.constants, calibration.field_ut, info,
                                 calibration.vector ? &*calibration.vector : nullptr));
}

}  // namespace

void write_run_report(const std::string& run_dir) {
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
    write_c_header(dir, *view.calibration, info);
  }
  // A campaign of several sensors: each its header, its identifiers prefixed with its name, so the
  // flight software includes them side by side with alignment.h.
  if (view.sensors.size() > 1) {
    for (const SensorView& s : view.sensors) {
      if (!s.calibration) continue;
      CHeaderInfo info;
      if (view.run) info.satellite = view.run->metadata.satellite;
      info.sensor = s.entry.name + (s.entry.device.empty() ? "" : " (" + s.entry.device + ")");
      info.prefix = s.entry.name;
      write_c_header(runfolder::sensor_dir(dir, s.entry.name), *s.calibration, info);
    }
  }
  if (view.alignment) {
    write_file_atomically(dir / runfolder::kAlignmentHeaderFileName,
                          alignment_c_header(runfolder::relative_alignments(*view.alignment),
                                             (dir / runfolder::AlignmentFile::kFileName).string()));
  }
  write_file_atomically(dir / runfolder::kReportFileName, rendered.html);
}

}  // namespace helmcal::report
