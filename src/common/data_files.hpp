#pragma once
// Where helmcal looks for a file that a config names (supply.register_map, ...): first beside the
// config itself, then in the share folder the executable ships with, so that a config copied out
// of the repository still finds `presets/riden-rd6012.yaml`. The share folder is found relative to
// the executable only (installed: <prefix>/bin/helmcal and <prefix>/share/helmcal; the build tree
// stages the same layout, src/app/CMakeLists.txt), never relative to the source tree.
#include <string>
#include <vector>

namespace helmcal {

// <prefix>/share/helmcal for the running executable (<prefix>/bin/helmcal). Absolute; empty if
// /proc/self/exe is unreadable.
std::vector<std::string> share_dirs();

struct ResolvedFile {
  std::string path;                  // absolute; empty when no candidate exists
  std::vector<std::string> tried;    // every absolute path looked at, in order
};

// `named` as written in the config at `config_path`. An absolute path is tried alone; a relative
// one against the config's folder, then against <share>/config/ of each share_dirs() entry (where
// the shipped configs and their presets are installed). A config that is a copy (a run folder's
// lab.yaml) names its files as the config it was copied from did: given that `origin_path`, a
// relative path is tried against the origin's folder first, then the copy's.
ResolvedFile resolve_config_file(const std::string& config_path, const std::string& named,
                                 const std::string& origin_path = "");

// "a, b and c", for messages listing the paths tried.
std::string tried_text(const std::vector<std::string>& tried);

}  // namespace helmcal
