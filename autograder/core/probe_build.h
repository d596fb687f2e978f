// Building a lab's probe: the student's edited files, compiled against the suite's own headers
// and linked with the lab's probe main (autograder/labs/<lab>/probe.cpp), `mc` and the channel.
//
// The probe is the only program that runs student code; the grader runs it as a child process.
#pragma once

#include "lab_spec.h"
#include "runner/child_process.h"

#include <optional>
#include <string>
#include <vector>

namespace mc::grade {

/// How long one compile of a student file may take (wall clock) unless the caller says.
inline constexpr double kCompileSeconds = 120;

struct ProbeBuild {
    bool ok = false;
    std::string binary;  ///< the probe's path when ok
    std::string log;     ///< the compiler's output (its first errors when !ok)
    std::string missing; ///< a student file that was not found, if that is why it failed
    /// The student file (its path in the submission) whose compile failed, if that is why.
    std::string failedSource;
    /// One line per earlier lab's file linked in (LabSpec::uses), saying whose copy it was.
    std::vector<std::string> reliedOn;
    /// Lines for LabSummary::notes: a student file that runs code before main (a constructor
    /// function or a global object with a constructor: an ELF .init_array or .ctors section).
    std::vector<std::string> notes;
    double seconds = 0.0;
};

/// Where a submission keeps `file` of `lab`: DIR/<lab>/<file> (laid out like labs/), else
/// DIR/<file> (a flat upload). Empty when neither exists.
std::string findStudentFile(const std::string& submissionDir, const std::string& lab,
                            const std::string& file);

/// Compile the probe of `spec` from the student files found in `submissionDir` into `workDir`.
/// The suite's headers always win: each student file is copied alone into workDir first, so an
/// edited header beside it cannot change the contract.
///
/// Each earlier lab's file in spec.uses comes from the first of: the suite's reference solution
/// (solutions/<lab>/<file>: an instructor's grading, where a bug in lab 3 must not cost points
/// in lab 4), the submission's own copy (a student release, which has no solutions), the
/// suite's labs/<lab>/<file>. ProbeBuild::reliedOn says which was used.
///
/// The student's files are compiled first, alone, as `studentUser` when given (it needs the
/// grader to run as root), with only the student-facing headers (labs/, common/) on the include
/// path; an earlier lab's file that is not the reference solution's is one of them. The grader's
/// files (the probe's main, the reference solution's earlier-lab files) and the link run as the
/// grader; the grader's files are compiled once and kept in the build's cache (object_cache.h).
/// With `courseFiles` (the reference solution's own probe), every file is the course's: all go
/// through the cache, and so does the linked probe. In workDir, the student's copies are in
/// student/ (owned by studentUser, mode 0700), the earlier labs' in uses/ (the grader's, 0700), and
/// workDir itself is 0711: the probe can be run by studentUser, but not the reference files read.
///
/// With `sandboxed`, each student compile runs in a sandbox (runner/sandbox.h) that sees only
/// the student-facing headers and the system's, writes only student/, and has 2 GiB of memory
/// for the compiler's processes together. The student's files are copied in, and the objects
/// copied out, by descriptor (O_NOFOLLOW, O_EXCL): a link put there cannot redirect the grader.
ProbeBuild buildProbe(const LabSpec& spec, const std::string& submissionDir,
                      const std::string& workDir,
                      const std::optional<UserId>& studentUser = std::nullopt,
                      bool sandboxed = false, double compileSeconds = kCompileSeconds,
                      bool courseFiles = false);

/// The sandbox a lab's probe runs in: the suite's scenes read-only (the probe's binary is added
/// by the caller), the lab's memory limit for all its processes together, no writable folder
/// but a private 64 MiB /tmp.
SandboxSpec probeSandbox(const LabSpec& spec);

/// The root of the mclab source tree the grader was built from (or $MCLAB_ROOT).
std::string suiteRoot();

/// Where a build folder goes when none is given: the temporary folder ($TMPDIR), except that a root
/// grader takes /tmp instead of one another user could change the entries of (not root's, or
/// writable by others without the sticky bit), where the folder could be swapped.
std::string buildFolderParent();

} // namespace mc::grade
