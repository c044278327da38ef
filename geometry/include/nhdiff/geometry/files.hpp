#pragma once
// Checked writes (issue 24 item 1), shared by the command line (results,
// CSV, the ledger) and the report's figure data.
#include <string>

#include "nhdiff/geometry/types.hpp"  // InputError

namespace nhdiff {

/// Write `contents` to `path`, checked: a regular file (or a new one) is
/// written to a temp file of this process in the same directory and renamed
/// over it, so a failure leaves the previous file intact; anything else (a
/// device, a pipe) is written in place.  Every failure — open, write,
/// flush, close, rename; a full disk, a file-size limit — is an InputError
/// naming `what` and the path, with the system's reason.  An empty path is
/// an InputError too.
void write_file_checked(const std::string& what, const std::string& path,
                        const std::string& contents);

/// Whether `path` names something other than a regular file that exists
/// (a device, a pipe).
bool is_special_file(const std::string& path);

}  // namespace nhdiff
