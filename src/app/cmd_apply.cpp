// `helmcal apply calibration.json DATA.csv [--out FILE]`: the corrected readings as CSV.
#include <fstream>
#include <iostream>
#include <memory>
#include <string>

#include "app/commands.hpp"
#include "common/error.hpp"
#include "report/apply_csv.hpp"
#include "common/durable_file.hpp"
#include "report/calibration_json.hpp"

namespace helmcal::app {

namespace {

struct ApplyArgs {
  std::string calibration_path;
  std::string data_path;
  std::string out_path;  // empty: stdout
};

int run_apply(const ApplyArgs& args) {
  const calibration::CalibrationReport calibration =
      report::read_calibration_json(args.calibration_path);
  std::ifstream in(args.data_path, std::ios::binary);
  if (!in) {
    throw InputError(args.data_path + ": cannot open; check the path of the data CSV");
  }
  // The whole output is made before anything is written: bad input leaves no half file.
  const std::string corrected = report::apply_calibration_csv(
      calibration.fit.constants, calibration.field_ut, in, args.data_path, args.calibration_path);
  if (args.out_path.empty()) {
    std::cout << corrected;
    std::cout.flush();
    if (!std::cout) throw JobError("cannot write the corrected CSV to stdout");
  } else {
    write_file_atomically(args.out_path, corrected);
  }
  if (!calibration.verdict.accepted) {
    std::cerr << "helmcal: warning: " << args.calibration_path
              << " holds a REJECTED calibration; the corrected values may be wrong\n";
  }
  return kExitDone;
}

}  // namespace

void add_apply_command(CLI::App& app, Runner& runner) {
  auto args = std::make_shared<ApplyArgs>();
  auto* cmd = app.add_subcommand(
      "apply",
      "Correct sensor readings with a calibration: writes DATA.csv's rows with four columns\n"
      "added, x_corrected, y_corrected, z_corrected and magnitude (all uT). Lines starting with\n"
      "'#' are kept. Nothing is written when the input is bad (exit 2, with file:line).");
  cmd->add_option("CALIBRATION", args->calibration_path,
                  "calibration.json from 'helmcal calibrate' or a run folder")
      ->required();
  cmd->add_option("DATA", args->data_path,
                  "CSV with a header row and columns x, y, z: sensor readings in uT, sensor frame")
      ->required();
  cmd->add_option("--out,-o", args->out_path,
                  "write the corrected CSV to this file (atomically) instead of stdout");
  cmd->callback([&runner, args] { runner.run = [args] { return run_apply(*args); }; });
}

}  // namespace helmcal::app
