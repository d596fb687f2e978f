// A catalogue entry given as a patch: its expect.json names a base file ("base", a path relative
// to the source root: a reference solution, or the student-style file of labs 1-2) and old/new
// replacement pairs ("replace") that turn the base into the mistake. check_submission writes the
// patched file into a temporary folder of its own and grades that, so a mistake reads as the lines
// it changes, and a base that drifts away from a pair fails loudly instead of grading a stale copy.
#ifndef MCLAB_AUTOGRADER_MISTAKES_PATCHED_SUBMISSION_H
#define MCLAB_AUTOGRADER_MISTAKES_PATCHED_SUBMISSION_H

#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace catalogue {

/// A patch that does not apply, or is malformed; what() names the entry, the pair and the fix.
struct PatchError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// Whether the entry's expect.json describes its submission as a patch ("base" or "replace").
bool isPatch(const nlohmann::json& expect);

/// `base` with each pair's "old" replaced by its "new", the pairs in order, each applied to the
/// text the pairs before it left. Every "old" must occur exactly once in that text; otherwise
/// throws PatchError naming `entry`, the pair (from 1) and its old text, and how to fix it.
std::string applyReplacements(const std::string& base, const nlohmann::json& replace,
                              const std::string& entry);

/// A patched file: its name (the base's: integrate.cpp, ...) and its text.
struct PatchedFile {
    std::filesystem::path name;
    std::string text;
};

/// Reads the entry's base (relative to `root`) and patches it. Throws PatchError for a pair that
/// does not apply, a malformed "base" or "replace", an unreadable base, or a file of the base's
/// name still in `entryDir` (a whole-file copy that the patch replaces).
PatchedFile patchedSubmission(const nlohmann::json& expect, const std::filesystem::path& root,
                              const std::filesystem::path& entryDir);

/// Writes `file` into the folder `dir`; returns its path. Throws PatchError when it cannot.
std::filesystem::path writeInto(const PatchedFile& file, const std::filesystem::path& dir);

/// Whether the entry ("<lab>/<id>") is a lab's catalogued mistake, which is written as a patch
/// unless its expect.json says why not: not a correct-* alternative, nor hostile/ or skeleton/.
bool isMistakeEntry(const std::string& entry);

/// "05_sphere_light/cone-pdf-no-2pi" for autograder/mistakes/05_sphere_light/cone-pdf-no-2pi.
std::string entryName(const std::filesystem::path& entryDir);

} // namespace catalogue

#endif
