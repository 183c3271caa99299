#include "sequencer/calibration_output.hpp"

#include <nlohmann/json.hpp>

#include "sequencer/durable_file.hpp"

#if __has_include("report/calibration_json.hpp")
#include "report/calibration_json.hpp"
#define HELMCAL_HAVE_REPORT_WRITER 1
#endif

namespace helmcal::sequencer {

void write_calibration_output(const std::string& path, const calibration::CalibrationReport& r) {
#ifdef HELMCAL_HAVE_REPORT_WRITER
  report::write_calibration_json(path, r);
#else
  using nlohmann::json;
  json constants, sigma;
  const auto v = r.fit.constants.to_vector();
  const auto s = r.fit.sigma.to_vector();
  for (int i = 0; i < calibration::kParameterCount; ++i) {
    constants[calibration::parameter_name(i)] = v(i);
    sigma[calibration::parameter_name(i)] = s(i);
  }
  auto stats = [](const calibration::ErrorStats& e) {
    return json{{"delta_min", e.delta_min}, {"delta_max", e.delta_max}, {"pp_ut", e.pp_ut}, {"std_ut", e.std_ut},
                {"mean_ut", e.mean_ut}};
  };
  const json out = {{"field_ut", r.field_ut},
                    {"solver", r.fit.solver},
                    {"iterations", r.fit.iterations},
                    {"converged", r.fit.converged},
                    {"constants", constants},
                    {"sigma", sigma},
                    {"before", stats(r.before)},
                    {"after", stats(r.after)},
                    {"noise_floor_ut", r.noise_floor_ut},
                    {"verdict", {{"accepted", r.verdict.accepted}, {"reasons", r.verdict.reasons}}}};
  write_file_replacing(path, out.dump(2) + "\n");
#endif
}

}  // namespace helmcal::sequencer
