#pragma once
// TIOCEXCL on an open tty: further open(2)s of it fail with EBUSY (tty_ioctl(4)), so no other
// program (a terminal emulator, a second helmcal that skipped the lab lock) can read the samples
// meant for us. Root (CAP_SYS_ADMIN) is exempt, as the kernel documents. The flag belongs to the
// tty, not to our descriptor: it is cleared before we close, so that our own reopen (after an
// unplug, or the next step) is not refused. Not a tty (a socket): nothing happens.
#include <sys/ioctl.h>

namespace helmcal::hardware {

inline void claim_exclusive_tty(int fd) noexcept {
  if (fd >= 0) (void)::ioctl(fd, TIOCEXCL);
}

inline void release_exclusive_tty(int fd) noexcept {
  if (fd >= 0) (void)::ioctl(fd, TIOCNXCL);
}

}  // namespace helmcal::hardware
