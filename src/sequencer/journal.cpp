#include "sequencer/journal.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <fstream>

#include "common/error.hpp"

namespace helmcal::sequencer {

void Journal::append(const runfolder::JournalRecord& record) {
  file_.append_synced(runfolder::to_json(record).dump() + "\n");
}

namespace {

// Folds one record into the summary; a later start record does not override the first hashes.
struct Summarise {
  JournalSummary& out;
  void operator()(const runfolder::StartRecord& r) const {
    if (!out.procedure_hash) out.procedure_hash = r.procedure_hash;
    if (!out.config_hash) out.config_hash = r.config_hash;
    out.csv_bytes = r.csv_bytes;
  }
  void operator()(const runfolder::StateRecord&) const {}
  void operator()(const runfolder::PointRecord& r) const {
    out.points_done[r.step].insert(r.point);
    out.csv_bytes = r.csv_bytes;
    out.points.push_back(r);
  }
  void operator()(const runfolder::StepDoneRecord& r) const {
    out.steps_done.insert(r.step);
    out.step_results[r.step] = r;
  }
  void operator()(const runfolder::EndRecord& r) const { out.outcome = r.outcome; }
  void operator()(const runfolder::GuardianRecord&) const {}  // the coils were made safe: nothing to redo
};

}  // namespace

JournalSummary read_journal(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": no journal here: is this a helmcal run folder?");
  JournalSummary out;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    runfolder::JournalRecord record;
    try {
      record = runfolder::journal_record_from_json(nlohmann::json::parse(line));
    } catch (const std::exception& e) {
      if (in.peek() == EOF) break;  // the torn tail of a crash: the step it described is redone
      throw InputError(fmt::format("{}:{}: not a journal record ({}): the journal is damaged", path, line_no, e.what()));
    }
    std::visit(Summarise{out}, record);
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
