#include "runfolder/run_file.hpp"

#include "runfolder/json_values.hpp"

namespace helmcal::runfolder {

using nlohmann::json;

void to_json(json& j, const RunFile& f) {
  json instruments = json::array();
  for (const Instrument& i : f.instruments) {
    json entry = {{"role", i.role}, {"device", i.device}};
    if (i.identification) entry["identification"] = *i.identification;
    instruments.push_back(entry);
  }
  j = {
      {"schema_version", f.schema_version},
      {"procedure", {{"name", f.procedure.name}, {"path", f.procedure.path}, {"hash", f.procedure.hash}}},
      {"config", {{"path", f.config.path}, {"hash", f.config.hash}}},
      {"metadata",
       {{"name", f.metadata.name},
        {"satellite", f.metadata.satellite},
        {"sensor", f.metadata.sensor},
        {"operator", f.metadata.operator_name}}},
      {"instruments", instruments},
      {"started", f.started},
      {"ended", f.ended ? json(*f.ended) : json(nullptr)},
      {"outcome", f.outcome},
      {"reason", f.reason},
      {"resumed", f.resumed},
      {"simulated", f.simulated},
      {"software", {{"name", f.software.name}, {"version", f.software.version}}},
  };
  if (f.ambient) j["ambient"] = {{"mode", f.ambient->mode}, {"threshold_ut", number_json(f.ambient->threshold_ut)}};
}

void from_json(const json& j, RunFile& f) {
  f.schema_version = read_schema_version(j, RunFile::kFileName);
  const json& p = j.at("procedure");
  f.procedure = {p.at("name").get<std::string>(), p.at("path").get<std::string>(), p.at("hash").get<std::string>()};
  const json& c = j.at("config");
  f.config = {c.at("path").get<std::string>(), c.at("hash").get<std::string>()};
  const json& m = j.at("metadata");
  f.metadata = {m.at("name").get<std::string>(), m.at("satellite").get<std::string>(),
                m.at("sensor").get<std::string>(), m.at("operator").get<std::string>()};
  f.instruments.clear();
  for (const json& i : array_at(j, "instruments")) {
    Instrument instrument{i.at("role").get<std::string>(), i.at("device").get<std::string>(), std::nullopt};
    if (i.contains("identification")) instrument.identification = i.at("identification").get<std::string>();
    f.instruments.push_back(instrument);
  }
  f.started = j.at("started").get<std::string>();
  const json& ended = j.at("ended");
  f.ended = ended.is_null() ? std::nullopt : std::optional<std::string>(ended.get<std::string>());
  f.outcome = j.at("outcome").get<std::string>();
  f.reason = j.at("reason").get<std::string>();
  f.resumed = j.at("resumed").get<bool>();
  f.simulated = j.at("simulated").get<bool>();
  const json& s = j.at("software");
  f.software = {s.at("name").get<std::string>(), s.at("version").get<std::string>()};
  f.ambient.reset();  // a run without a monitor, or one from before the key, has none
  if (j.contains("ambient")) {
    const json& a = j.at("ambient");
    f.ambient = AmbientRef{a.at("mode").get<std::string>(), a.at("threshold_ut").get<double>()};
  }
}

}  // namespace helmcal::runfolder
