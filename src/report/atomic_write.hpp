#pragma once
// Files a reader may open at any time (report.html while the sequencer rewrites it, a corrected
// CSV) are written to a temporary name in the same folder and renamed: a reader sees the old
// file or the new one, never half of one.
#include <filesystem>
#include <string_view>

namespace helmcal::report {

// Throws JobError naming the path and the system's reason when the file cannot be written.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

}  // namespace helmcal::report
