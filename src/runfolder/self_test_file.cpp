#include "runfolder/self_test_file.hpp"

namespace helmcal::runfolder {

using nlohmann::json;

void to_json(json& j, const SelfTestFile& f) {
  j = {{"schema_version", f.schema_version},
       {"supported", f.supported},
       {"passed", f.passed},
       {"detail", f.detail},
       {"time", f.time}};
  put_optional(j, "positive_bias_counts", f.positive_bias_counts, vec3_json);
  put_optional(j, "negative_bias_counts", f.negative_bias_counts, vec3_json);
}

void from_json(const json& j, SelfTestFile& f) {
  f.schema_version = read_schema_version(j, SelfTestFile::kFileName);
  f.supported = j.at("supported").get<bool>();
  f.passed = j.at("passed").get<bool>();
  f.positive_bias_counts = get_optional<Vec3>(j, "positive_bias_counts", vec3_from);
  f.negative_bias_counts = get_optional<Vec3>(j, "negative_bias_counts", vec3_from);
  f.detail = j.at("detail").get<std::string>();
  f.time = j.at("time").get<std::string>();
}

}  // namespace helmcal::runfolder
