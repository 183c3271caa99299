#pragma once
// Every key path of a JSON document ("procedure.name", "reversals[].axis"), sorted, so a test can
// compare a file's shape with the golden list of the keys users and tools read.
#include <nlohmann/json.hpp>

#include <set>
#include <string>
#include <vector>

namespace helmcal::runfolder::test {

inline void collect_key_paths(const nlohmann::json& j, const std::string& prefix, std::set<std::string>& out) {
  if (j.is_object()) {
    for (const auto& [key, value] : j.items()) {
      const std::string path = prefix.empty() ? key : prefix + "." + key;
      out.insert(path);
      collect_key_paths(value, path, out);
    }
  } else if (j.is_array()) {
    for (const auto& element : j) collect_key_paths(element, prefix + "[]", out);
  }
}

inline std::vector<std::string> key_paths(const nlohmann::json& j) {
  std::set<std::string> paths;
  collect_key_paths(j, "", paths);
  return {paths.begin(), paths.end()};
}

}  // namespace helmcal::runfolder::test
