#pragma once
// The whole command line of helmcal: main() calls this and nothing else, so the executable's own
// translation unit includes no CLI11 and compiles in a moment, at the end of the build when it
// would run on one core alone; this part compiles with the other commands, beside the libraries.

namespace helmcal::app {

// Parses argv, runs the subcommand and returns the process's exit code (kExitDone, kExitBadInput,
// kExitFailed, or the subcommand's own).
int run_helmcal(int argc, char** argv, const char* version);

}  // namespace helmcal::app
