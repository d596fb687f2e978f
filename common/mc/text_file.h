// Writing whole text files so that a reader never sees half of one.
#pragma once

#include <string>

namespace mc {

/// Write `contents` to `path` through a new temporary file beside it (mkstemp: `path`.XXXXXX)
/// and a rename: after a crash, the file is either the old one or the new one, never a mix. A
/// link at `path` is replaced, not written through. The file gets mode 0666 less the umask.
/// Returns false and sets `error` (path and reason).
bool writeTextFileAtomically(const std::string& path, const std::string& contents,
                             std::string* error);

} // namespace mc
