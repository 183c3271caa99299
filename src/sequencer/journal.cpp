#include "sequencer/journal.hpp"

#include <cstdio>
#include <fstream>

#include "common/error.hpp"

namespace helmcal::sequencer {

void Journal::append(nlohmann::json record) { file_.append(record.dump() + "\n"); }

JournalSummary read_journal(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": no journal here: is this a helmcal run folder?");
  JournalSummary out;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    nlohmann::json rec;
    try {
      rec = nlohmann::json::parse(line);
    } catch (const nlohmann::json::exception&) {
      if (in.peek() == EOF) break;  // the torn tail of a crash: the step it described is redone
      throw InputError(path + ":" + std::to_string(line_no) + ": not a JSON record: the journal is damaged");
    }
    const std::string event = rec.value("event", "");
    if (rec.contains("csv_bytes")) out.csv_bytes = rec["csv_bytes"].get<std::uint64_t>();
    if (event == "start") {
      if (!out.procedure_hash) out.procedure_hash = rec.value("procedure_hash", "");
      if (!out.config_hash) out.config_hash = rec.value("config_hash", "");
    } else if (event == "point") {
      out.points_done[rec.at("step").get<int>()].insert(rec.at("point").get<long>());
    } else if (event == "step_done") {
      const int step = rec.at("step").get<int>();
      out.steps_done.insert(step);
      out.step_results[step] = rec;
    } else if (event == "end") {
      out.outcome = rec.value("outcome", "");
    }
  }
  return out;
}

std::string text_hash(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace helmcal::sequencer
