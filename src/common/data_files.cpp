#include "common/data_files.hpp"

#include <filesystem>

namespace helmcal {

namespace fs = std::filesystem;

std::vector<std::string> share_dirs() {
  std::vector<std::string> out;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return out;
  // build/src/app/helmcal -> build/src/share/helmcal (staged); /usr/bin/helmcal -> /usr/share/helmcal.
  out.push_back((exe.parent_path().parent_path() / "share" / "helmcal").lexically_normal().string());
  return out;
}

ResolvedFile resolve_config_file(const std::string& config_path, const std::string& named,
                                 const std::string& origin_path) {
  ResolvedFile r;
  const fs::path p(named);
  std::vector<fs::path> candidates;
  if (p.is_absolute()) {
    candidates.push_back(p);
  } else {
    std::error_code ec;
    if (!origin_path.empty()) candidates.push_back(fs::absolute(fs::path(origin_path).parent_path() / p, ec));
    candidates.push_back(fs::absolute(fs::path(config_path).parent_path() / p, ec));
    for (const auto& share : share_dirs()) candidates.push_back(fs::path(share) / "config" / p);
  }
  for (const auto& c : candidates) {
    const std::string text = c.lexically_normal().string();
    // The same folder twice (a config inside the share folder itself): looked at once.
    bool seen = false;
    for (const auto& t : r.tried) seen = seen || t == text;
    if (seen) continue;
    r.tried.push_back(text);
    std::error_code ec;
    if (r.path.empty() && fs::is_regular_file(c, ec)) r.path = text;
  }
  return r;
}

std::string tried_text(const std::vector<std::string>& tried) {
  std::string out;
  for (std::size_t i = 0; i < tried.size(); ++i) {
    if (i > 0) out += i + 1 == tried.size() ? " and " : ", ";
    out += tried[i];
  }
  return out;
}

}  // namespace helmcal
