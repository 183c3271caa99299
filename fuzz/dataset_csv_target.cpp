// Fuzz target: the dataset CSV reader of `helmcal calibrate` (src/runfolder/dataset_file.hpp), and
// the CSV reader of `helmcal apply` (src/report/apply_csv.hpp) on the same bytes.
#include <sstream>
#include <string>

#include "calibration/constants.hpp"
#include "common/error.hpp"
#include "fuzz/fuzz_support.hpp"
#include "fuzz/fuzz_target.hpp"
#include "report/apply_csv.hpp"
#include "runfolder/dataset_file.hpp"

HELMCAL_FUZZ_TARGET(dataset_csv) {
  const std::string_view text = as_text(data, size);
  {
    const TempFile file("data.csv", text);
    try {
      (void)runfolder::read_dataset(file.path());
    } catch (const InputError&) {
    } catch (const std::exception& e) {
      unexpected("dataset_csv (read_dataset)", e.what());
    }
  }
  try {
    std::istringstream csv{std::string(text)};
    (void)report::apply_calibration_csv(calibration::Constants{}, 60.0, csv, "fuzz.csv", "fuzz.json");
  } catch (const InputError&) {
  } catch (const std::exception& e) {
    unexpected("dataset_csv (apply_calibration_csv)", e.what());
  }
  return 0;
}
