#include "sequencer/measurements_repair.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>

#include "common/durable_file.hpp"
#include "common/error.hpp"

namespace helmcal::sequencer {

namespace fs = std::filesystem;

void repair_measurements(const std::string& path, const JournalSummary& journal) {
  const std::uint64_t confirmed_bytes = journal.csv_bytes;
  if (confirmed_bytes == 0) return;  // the run never created its csv
  const std::uint64_t csv_bytes = fs::exists(path) ? fs::file_size(path) : 0;
  if (csv_bytes >= confirmed_bytes) {
    if (csv_bytes > confirmed_bytes) truncate_file(path, confirmed_bytes);
    return;
  }
  auto cannot = [&] {
    return InputError(fmt::format(
        "{}: {} bytes where the journal confirmed {}, and the journal cannot restore the missing rows; "
        "the run folder is damaged: start a new run",
        path, csv_bytes, confirmed_bytes));
  };
  // Offsets grow in journal order: the first point ending past the csv's end is the first lost.
  const auto& points = journal.points;
  const auto first_lost =
      std::find_if(points.begin(), points.end(), [&](const runfolder::PointRecord& r) { return r.csv_bytes > csv_bytes; });
  if (first_lost == points.end() || !first_lost->csv_rows) throw cannot();
  const std::uint64_t restore_from = first_lost->csv_bytes - first_lost->csv_rows->size();
  if (restore_from > csv_bytes) throw cannot();
  if (std::any_of(first_lost, points.end(), [](const runfolder::PointRecord& r) { return !r.csv_rows; })) throw cannot();

  truncate_file(path, restore_from);  // a row cut in the middle goes too: it is restored whole
  AppendFile csv(path);
  for (auto it = first_lost; it != points.end(); ++it) csv.append_unsynced(*it->csv_rows);
  csv.sync();
  if (csv.size() != confirmed_bytes) throw cannot();
}

}  // namespace helmcal::sequencer
