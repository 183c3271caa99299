#pragma once
// Page faults were the largest single cost of `helmcal calibrate` on 10^5 rows: about 6000 of
// them (26 MB of rows, points and directions touched for the first time), at a few us each on
// this kind of virtual machine, a quarter of the process's CPU time (docs/calibration.md,
// Performance). So the process keeps one heap: freed blocks stay in it for the next step
// instead of going back to the kernel (by default glibc unmaps every freed block above 128 kB,
// and the next step faults fresh zeroed pages in again), the heap grows once by 64 MB, and that
// region is advised to transparent huge pages (Debian's default THP mode is madvise): one fault
// per 2 MB instead of per 4 kB. Numbers are unaffected: only where the memory comes from changes.
// Where THP is off the advice is refused and the heap behaves as before.
namespace helmcal::app {

// Call once, at the start of a command that builds large arrays and ends soon after (calibrate).
// Best effort: never fails, changes no result.
void use_one_heap_of_huge_pages();

}  // namespace helmcal::app
