#include "hardware/serial/device_path.hpp"

#include <filesystem>
#include <system_error>

namespace helmcal::hardware {

std::string resolve_device_path(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_symlink(path, ec)) return path;
  const std::filesystem::path real = std::filesystem::canonical(path, ec);
  return ec ? path : real.string();
}

}  // namespace helmcal::hardware
