// `helmcal report RUN_DIR`: remakes report.html, figures/*.svg and calibration.h of a run folder.
#include <filesystem>
#include <iostream>
#include <string>

#include "app/commands.hpp"
#include "common/error.hpp"
#include "report/run_report.hpp"
#include "runfolder/file_names.hpp"

namespace helmcal::app {

void add_report_command(CLI::App& app, Runner& runner) {
  auto* cmd = app.add_subcommand(
      "report",
      "Remake the report of a run folder: report.html (self-contained: open it in any browser),\n"
      "figures/*.svg and calibration.h (C99 header for the flight software). Works on a partial\n"
      "or failed run, and on the output folder of 'helmcal calibrate' (add dataset.csv there for\n"
      "the error maps); what is missing is listed in the report.");
  auto run_dir = std::make_shared<std::string>();
  cmd->add_option("RUN_DIR", *run_dir, "run folder (runs/<stamp>-<name>/) or calibrate's --out folder")
      ->required();
  cmd->callback([&runner, run_dir] {
    runner.run = [run_dir]() -> int {
      report::write_run_report(*run_dir);
      std::cout << "wrote " << (std::filesystem::path(*run_dir) / runfolder::kReportFileName).string() << "\n";
      return kExitDone;
    };
  });
}

}  // namespace helmcal::app
