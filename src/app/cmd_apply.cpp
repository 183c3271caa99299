// `helmcal apply calibration.json DATA.csv [--out FILE]`: the corrected readings as CSV.
#include <fstream>
#include <iostream>
#include <memory>
#include <string>

#include "app/commands.hpp"
#include "common/error.hpp"
#include "report/apply_csv.hpp"
#include "common/durable_file.hpp"
#include "runfolder/calibration_file.hpp"

namespace helmcal::app {

namespace {

struct ApplyArgs {
  std::string calibration_path;
  std::string data_path;
  std::string out_path;  // empty: stdout
  std::string method = "scalar";  // scalar | vector
  bool force = false;             // apply a rejected calibration anyway
};

int run_apply(const ApplyArgs& args) {
  const calibration::CalibrationReport calibration =
      runfolder::read_calibration_json(args.calibration_path);
  const bool vector = args.method == "vector";
  if (vector && !calibration.vector)
    throw InputError(args.calibration_path +
                     ": holds no vector calibration; make one with 'helmcal calibrate DATA.csv "
                     "--method vector' (the data need bx,by,bz), or apply with --method scalar");
  const calibration::Verdict& verdict = vector ? calibration.vector->verdict : calibration.verdict;
  std::ifstream in(args.data_path, std::ios::binary);
  if (!in) {
    throw InputError(args.data_path + ": cannot open; check the path of the data CSV");
  }
  // The whole output is made before anything is written: bad input leaves no half file.
  const std::string corrected = report::apply_calibration_csv(
      vector ? calibration.vector->fit.constants : calibration.fit.constants, calibration.field_ut,
      in, args.data_path, args.calibration_path, vector ? &calibration.vector->rotation : nullptr);
  // Checked after the data, so a broken data file is named first; nothing is written either way.
  if (!verdict.accepted && !args.force) {
    std::string why;
    for (const std::string& reason : verdict.reasons) why += "\n  - " + reason;
    throw InputError(args.calibration_path + ": holds a REJECTED " + args.method +
                     " calibration; recalibrate, or pass --force to apply it anyway" + why);
  }
  if (args.out_path.empty()) {
    std::cout << corrected;
    std::cout.flush();
    if (!std::cout) throw JobError("cannot write the corrected CSV to stdout");
  } else {
    write_file_atomically(args.out_path, corrected);
  }
  if (!verdict.accepted) {
    std::cerr << "helmcal: warning: " << args.calibration_path
              << " holds a REJECTED calibration, applied because of --force; the corrected values "
                 "may be wrong\n";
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
  cmd->add_option("--method", args->method,
                  "scalar: the 12 constants, sensor frame (default); vector: R . g(raw), the field "
                  "in the fixture frame (needs a calibration made with --method vector or all)")
      ->check(CLI::IsMember({"scalar", "vector"}))
      ->capture_default_str();
  cmd->add_flag("--force", args->force,
                "apply a calibration whose fit was rejected (accepted=false); without it apply "
                "refuses (exit 2)");
  cmd->add_option("--out,-o", args->out_path,
                  "write the corrected CSV to this file (atomically) instead of stdout");
  cmd->callback([&runner, args] { runner.run = [args] { return run_apply(*args); }; });
}

}  // namespace helmcal::app
