#include "runfolder/journal_records.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "runfolder/file_names.hpp"
#include "runfolder/json_values.hpp"
#include "runfolder/schema.hpp"

namespace helmcal::runfolder {

using nlohmann::json;

namespace {

// One overload per record: the event name and the keys, in the order they were always written.
json keys(const StartRecord& r) {
  // Each start record (a run, or a resume) carries the journal's schema_version.
  return {{"event", "start"},   {"schema_version", kSchemaVersion}, {"procedure_hash", r.procedure_hash},
          {"config_hash", r.config_hash}, {"resume", r.resume},     {"time", r.time},
          {"csv_bytes", r.csv_bytes}};
}
json keys(const StateRecord& r) {
  return {{"event", "state"}, {"from", r.from}, {"to", r.to}, {"reason", r.reason}, {"time", r.time}};
}
json keys(const PointRecord& r) {
  json j = {{"event", "point"}, {"step", r.step}, {"orientation", r.orientation}, {"point", r.point},
            {"csv_bytes", r.csv_bytes}};
  if (r.csv_rows) j["csv_rows"] = *r.csv_rows;
  return j;
}
json keys(const StepDoneRecord& r) {
  json j = {{"event", "step_done"}, {"step", r.step}, {"kind", r.kind}};
  if (r.earth_field_ut) j["earth_field_ut"] = vec3_json(*r.earth_field_ut);
  if (r.matrix_used_ut_per_a) j["matrix_used_ut_per_a"] = mat3_json(*r.matrix_used_ut_per_a);
  if (r.monitor_earth_field_ut) j["monitor_earth_field_ut"] = vec3_json(*r.monitor_earth_field_ut);
  if (r.monitor_matrix_ut_per_a) j["monitor_matrix_ut_per_a"] = mat3_json(*r.monitor_matrix_ut_per_a);
  j["time"] = r.time;
  return j;
}
json keys(const EndRecord& r) {
  return {{"event", "end"}, {"outcome", r.outcome}, {"reason", r.reason}, {"time", r.time}};
}

json keys(const GuardianRecord& r) {
  return {{"event", "guardian"}, {"action", r.action}, {"detail", r.detail}, {"time", r.time}};
}

}  // namespace

json to_json(const JournalRecord& record) {
  return std::visit([](const auto& r) { return keys(r); }, record);
}

JournalRecord journal_record_from_json(const json& j) {
  const std::string event = j.at("event").get<std::string>();
  if (event == "start") {
    read_schema_version(j, kJournalFileName);  // refuses a journal of a newer helmcal
    return StartRecord{j.at("procedure_hash").get<std::string>(), j.at("config_hash").get<std::string>(),
                       j.value("resume", false), j.value("time", ""), j.value("csv_bytes", std::uint64_t{0})};
  }
  if (event == "state") {
    return StateRecord{j.at("from").get<std::string>(), j.at("to").get<std::string>(), j.value("reason", ""),
                       j.value("time", "")};
  }
  if (event == "point") {
    PointRecord r{j.at("step").get<int>(), j.at("orientation").get<std::string>(), j.at("point").get<long>(),
                  j.at("csv_bytes").get<std::uint64_t>(), std::nullopt};
    if (j.contains("csv_rows")) r.csv_rows = j["csv_rows"].get<std::string>();
    return r;
  }
  if (event == "step_done") {
    StepDoneRecord r{j.at("step").get<int>(), j.at("kind").get<std::string>(), j.value("time", ""), {}, {}, {}, {}};
    if (j.contains("earth_field_ut")) r.earth_field_ut = vec3_from(j["earth_field_ut"]);
    if (j.contains("matrix_used_ut_per_a")) r.matrix_used_ut_per_a = mat3_from(j["matrix_used_ut_per_a"]);
    if (j.contains("monitor_earth_field_ut")) r.monitor_earth_field_ut = vec3_from(j["monitor_earth_field_ut"]);
    if (j.contains("monitor_matrix_ut_per_a")) r.monitor_matrix_ut_per_a = mat3_from(j["monitor_matrix_ut_per_a"]);
    return r;
  }
  if (event == "end") {
    return EndRecord{j.at("outcome").get<std::string>(), j.value("reason", ""), j.value("time", "")};
  }
  if (event == "guardian") {
    return GuardianRecord{j.at("action").get<std::string>(), j.value("detail", ""), j.value("time", "")};
  }
  throw std::invalid_argument(fmt::format("unknown journal event '{}'", event));
}

}  // namespace helmcal::runfolder
