// A catalogue entry given as a patch: its expect.json names a base file ("base", a path relative
// to the source root: a reference solution, or the student-style file of labs 1-2) and old/new
// replacement pairs ("replace") that turn the base into the submission; a submission of several
// files lists one such patch a file ("files"). check_submission writes the patched files into a
// temporary folder of its own and grades that, so an entry reads as the lines it changes, and a
// base that drifts away from a pair fails loudly instead of grading a stale copy.
#ifndef MCLAB_AUTOGRADER_MISTAKES_PATCHED_SUBMISSION_H
#define MCLAB_AUTOGRADER_MISTAKES_PATCHED_SUBMISSION_H

#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace catalogue {

/// A patch that does not apply, or is malformed; what() names the entry, the pair and the fix.
struct PatchError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// Whether the entry's expect.json describes its submission as a patch ("base", "replace" or
/// "files").
bool isPatch(const nlohmann::json& expect);

/// `base` with each pair's "old" replaced by its "new", the pairs in order, each applied to the
/// text the pairs before it left. Every "old" must occur exactly once in that text; otherwise
/// throws PatchError naming `entry`, the file (`file`, "files[1]", when it is not the entry's
/// only one), the pair (from 1) and its old text, and how to fix it.
std::string applyReplacements(const std::string& base, const nlohmann::json& replace,
                              const std::string& entry, const std::string& file = "");

/// A patched file: its name (the base's: integrate.cpp, ...) and its text.
struct PatchedFile {
    std::filesystem::path name;
    std::string text;
};

/// The entry's submission: its base (relative to `root`) patched by "replace", or each of
/// "files" ({"base", "replace"}; without "replace" that file is its base as it is). Throws
/// PatchError for a pair that does not apply, a malformed "base", "replace" or "files", an
/// unreadable base, two files of one name, or a file of a base's name still in `entryDir` (a
/// whole-file copy that the patch replaces).
std::vector<PatchedFile> patchedSubmission(const nlohmann::json& expect,
                                           const std::filesystem::path& root,
                                           const std::filesystem::path& entryDir);

/// Writes `files` into the folder `dir`; returns their paths. Throws PatchError when it cannot.
std::vector<std::filesystem::path> writeInto(const std::vector<PatchedFile>& files,
                                             const std::filesystem::path& dir);

/// "05_sphere_light/cone-pdf-no-2pi" for autograder/mistakes/05_sphere_light/cone-pdf-no-2pi.
std::string entryName(const std::filesystem::path& entryDir);

} // namespace catalogue

#endif
