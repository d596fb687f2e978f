// Grading a whole folder of submissions: `mclab-grade --batch DIR`.
//
// DIR holds one entry per student: a folder with that student's edited lab files (laid out like
// labs/ or flat, as for --submission; any subset of the labs' files). Each folder is graded by a
// separate mclab-grade process (run through the sandbox runner, child_process.h), several at
// once, each under an overall wall-clock limit, so that nothing one submission does (a compile
// error, a crash, a hang, a grader failure) can stop or change the grading of the others.
//
// Output, in OUT (default: DIR's path with "-results" appended, beside DIR):
//   OUT/<student>/results.json  Gradescope results.json, as a single grade writes it; complete
//                               (every test of every graded lab) even when grading stopped early
//   OUT/<student>/grade.log     what the grader printed (the terminal report and build messages)
//   OUT/summary.csv             one row per student and lab (RFC 4180 quoting):
//                               student,lab,score,max_score,failed_tests,seed,note
#pragma once

#include "core/lab_spec.h"

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace mc::grade {

struct BatchOptions {
    std::string dir;                ///< the folder of submissions
    std::string out;                ///< where results go; "" for defaultBatchOut(dir)
    std::string grader;             ///< the mclab-grade program that grades one submission
    std::vector<std::string> labs;  ///< lab folder names to grade, in order
    unsigned jobs = 0;              ///< submissions graded at once; 0: the number of cores
    double submissionSeconds = 0.0; ///< wall-clock limit per submission; 0: defaultSeconds()
    double timeLimit = 0.0;         ///< passed on as --time-limit (0: each lab's own)
    bool seedGiven = false;         ///< every submission uses `seed` (else a random one each)
    std::uint64_t seed = 0;
    std::string runAs; ///< passed on as --run-as (""; each grader runs as this program's user)
    bool trustSubmission = false; ///< passed on as --trust-submission
};

/// DIR's path without trailing slashes, plus "-results": "subs/" -> "subs-results".
std::string defaultBatchOut(const std::string& dir);

/// A generous limit for grading one submission: 120 s per lab for the builds plus twice every
/// test's probe limit (`timeLimit` when > 0, else the lab's own).
double defaultSubmissionSeconds(const std::vector<LabSpec>& labs, double timeLimit);

/// One CSV field, quoted (RFC 4180: "..." with inner quotes doubled) when it holds a comma,
/// quote, CR, LF, or leading/trailing space; a field starting with = + - @ gets a leading ' so a
/// spreadsheet does not run it as a formula (student folder names are untrusted).
std::string csvField(const std::string& text);

/// How the results file that mclab-grade puts in place before grading begins starts its output.
inline constexpr const char* kUnfinishedOutput = "grading did not finish: 0 points.";

/// Complete a results.json: every test of `labs` present once (a missing one is added as failed,
/// 0 points, its output `note`), the total score recomputed, and `note` (when not empty) put
/// first in the top-level output. `partial` may be null or not an object (no usable file), or
/// mclab-grade's placeholder (kUnfinishedOutput), which counts as none.
nlohmann::json completeResults(const nlohmann::json& partial, const std::vector<LabSpec>& labs,
                               const std::string& note, std::uint64_t seed);

/// One CSV row per lab of `labs` from a complete results.json.
struct LabRow {
    std::string lab;
    double score = 0.0, maxScore = 0.0;
    std::vector<std::string> failed; ///< test ids (names when the lab's data does not know them)
    std::string note;                ///< e.g. "did not build", "no integrate.cpp in the submission"
};
std::vector<LabRow> labRows(const nlohmann::json& results, const std::vector<LabSpec>& labs);

/// Grade every submission in options.dir; prints progress and a summary line. Returns 0 when
/// the batch ran (whatever the scores), 2 when it could not (no such folder, OUT not writable).
int runBatch(const BatchOptions& options);

} // namespace mc::grade
