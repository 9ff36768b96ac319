// Log priorities for the journal: when systemd connects stderr to the journal (JOURNAL_STREAM names its
// device and inode), each line the firmware writes to stderr (faults, refused files) is prefixed "<3>" so
// that it is stored at error priority (`journalctl -p err`, flash.sh's health check); stdout stays at info.
#pragma once

namespace gd::hal {

// Call once at start-up, before anything is printed. Returns true when stderr now carries priorities.
bool journal_priorities_for_stderr();

}  // namespace gd::hal
