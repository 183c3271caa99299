#pragma once
// On --resume, measurements.csv is made to hold exactly the rows the journal confirmed. The csv
// is appended without a sync of its own (the point's journal record, which carries the rows, is
// the one sync), so after a crash it may hold rows of a point the journal never confirmed (a
// kill between the two appends), or, after a power cut, lack rows the journal has.
#include <string>

#include "sequencer/journal.hpp"

namespace helmcal::sequencer {

// Cuts rows past the last confirmed point; appends the confirmed rows the csv lost, from the
// journal, and syncs. Throws InputError when the csv lost more than the journal can restore
// (a missing file, or a journal written before records carried their rows).
void repair_measurements(const std::string& path, const JournalSummary& journal);

}  // namespace helmcal::sequencer
