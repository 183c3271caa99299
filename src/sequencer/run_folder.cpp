#include "sequencer/run_folder.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/error.hpp"
#include "common/durable_file.hpp"
#include "runfolder/file_names.hpp"
#include "sequencer/time_text.hpp"

namespace helmcal::sequencer {

namespace fs = std::filesystem;

namespace {
// mkdir fails if the path exists: the check and the creation are one step, so two runs started
// at once cannot share a folder.
bool make_new_dir(const fs::path& p) {
  if (::mkdir(p.c_str(), 0755) == 0) return true;
  if (errno == EEXIST) return false;
  throw JobError(p.string() + ": cannot create the run folder (" + std::strerror(errno) + ")");
}
}  // namespace

std::string create_run_folder(const std::optional<std::string>& out, const std::string& runs_root,
                              const std::string& name, std::chrono::system_clock::time_point now) {
  if (out) {
    const fs::path p(*out);
    if (p.has_parent_path()) fs::create_directories(p.parent_path());
    if (!make_new_dir(p)) {
      if (!fs::is_directory(p) || !fs::is_empty(p)) {
        throw InputError("--out " + *out + ": already exists and is not an empty folder: choose a new folder "
                         "(runs are never overwritten), or use --resume to continue that run");
      }
    }
    return p.string();
  }
  fs::create_directories(runs_root);
  const std::string base = folder_stamp(now) + "-" + name;
  for (int n = 1; n < 1000; ++n) {
    const fs::path p = fs::path(runs_root) / (n == 1 ? base : base + "-" + std::to_string(n));
    if (make_new_dir(p)) return p.string();
  }
  throw JobError(runs_root + ": cannot find a free run folder name for " + base);
}

void copy_inputs(const std::string& run_dir, const std::string& procedure_text, const std::string& config_text) {
  write_file_atomically((fs::path(run_dir) / runfolder::kProcedureFileName).string(), procedure_text);
  write_file_atomically((fs::path(run_dir) / runfolder::kLabConfigFileName).string(), config_text);
}

std::string read_text_file(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read the " + what + " (check the path)");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace helmcal::sequencer
