// Writing whole text files so that a reader never sees half of one.
#pragma once

#include <string>

namespace mc {

/// Write `contents` to `path` through `path`.tmp and a rename: after a crash, the file is either
/// the old one or the new one, never a mix. Returns false and sets `error` (path and reason).
bool writeTextFileAtomically(const std::string& path, const std::string& contents,
                             std::string* error);

} // namespace mc
