#pragma once
// Where a sensor's own files go in the run folder: at the top for the primary (where a one-sensor
// run has them) and, in a campaign of several sensors, in sensors/NAME/ for every sensor.
#include <filesystem>
#include <string>
#include <vector>

#include "common/durable_file.hpp"
#include "runfolder/file_names.hpp"
#include "sequencer/step_context.hpp"

namespace helmcal::sequencer {

inline std::vector<std::filesystem::path> sensor_file_paths(const std::string& run_dir,
                                                            const std::vector<SensorUnderTest>& sensors,
                                                            const std::string& sensor, const char* file_name) {
  std::vector<std::filesystem::path> out;
  if (!sensors.empty() && sensors.front().name == sensor) out.push_back(std::filesystem::path(run_dir) / file_name);
  if (sensors.size() > 1) out.push_back(runfolder::sensor_dir(run_dir, sensor) / file_name);
  return out;
}

// The same text to each of the sensor's places, each written atomically.
inline void write_sensor_file(const std::string& run_dir, const std::vector<SensorUnderTest>& sensors,
                              const std::string& sensor, const char* file_name, const std::string& text) {
  for (const auto& path : sensor_file_paths(run_dir, sensors, sensor, file_name)) {
    std::filesystem::create_directories(path.parent_path());
    write_file_atomically(path.string(), text);
  }
}

}  // namespace helmcal::sequencer
