// What a grading run found: one TestResult per test, gathered in a GradeReport.
//
// Every report format (terminal, Gradescope results.json, JUnit XML, HTML) is written from this
// structure alone, so they cannot disagree.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace mc::grade {

enum class Visibility { Visible, Hidden, AfterDueDate, AfterPublished };
const char* visibilityName(Visibility v); // Gradescope's spelling: "visible", "hidden", ...

enum class Status { Passed, Failed, NotImplemented, Error };
const char* statusName(Status s); // "passed", "failed", "not implemented", "error"

/// The current UTC time as ISO 8601, e.g. "2026-12-14T03:50:00Z", for reports and metadata.
std::string isoTimeNow();

/// A figure a test attaches for the HTML report (a PNG or SVG file beside the report).
struct Attachment {
    std::string title;
    std::string file; ///< path relative to the HTML report's folder
};

struct TestResult {
    std::string lab;  ///< e.g. "01_integrate"
    std::string id;   ///< stable id within the lab, e.g. "integrate_unbiased"
    std::string name; ///< one line for people, e.g. "integrate() is unbiased"
    double score = 0.0;
    double maxScore = 0.0;
    Status status = Status::Error;
    Visibility visibility = Visibility::Visible;
    /// One line: what was checked and the numbers, e.g. "mean 1.9734 vs 1.7761 at N = 10, t = 41.2
    /// (p = 3e-300 < α = 3.3e-6)". For passed tests too.
    std::string summary;
    /// Further lines: each check's figures, what was expected.
    std::vector<std::string> details;
    /// The catalogued mistake the result looks like, if any ("divides by n - 1 instead of n"),
    /// or "" when it matches none or the test passed.
    std::string diagnosis;
    /// Mistakes this test's evidence contradicts, each in one function: its prediction for that
    /// function was evaluated at every case the test ran, and the observations did not fit it.
    /// Another test that examines the function and whose diagnosis begins with the mistake has
    /// its name withheld (diagnosis_rule.h); the same mistake in another function is not ruled
    /// out (a student's three estimators are three pieces of code).
    struct RuledOut {
        std::string function; ///< the student function judged, e.g. "pathTraceMis"
        std::string mistake;  ///< the beginning of the diagnosis that would name it
    };
    std::vector<RuledOut> ruledOut;
    /// Earlier labs' functions this test relied on, e.g. "lab 2: jittered2D (reference version)".
    std::vector<std::string> reliedOn;
    int statisticalChecks = 0; ///< p-value comparisons made, each at the run's per-check α
    double seconds = 0.0;      ///< wall time of the test, student code included
    std::string studentOutput; ///< what the student's code printed, truncated
    std::vector<Attachment> attachments;
};

struct LabSummary {
    std::string lab;
    std::string title;
    bool built = false;
    std::string buildLog; ///< the compiler's first errors when the build failed
    /// What the build noticed that costs no points but an instructor may want to see, one line
    /// each (e.g. student code that runs before main).
    std::vector<std::string> notes;
    double score = 0.0, maxScore = 0.0;
};

struct GradeReport {
    std::uint64_t seed = 0;     ///< --seed reproduces the run exactly
    double familyAlpha = 1e-4;  ///< family-wise false-failure probability of the run
    double perCheckAlpha = 0.0; ///< Šidák: 1 - (1 - familyAlpha)^(1 / totalChecks)
    int totalChecks = 0;
    std::string submission; ///< the graded folder
    std::string startedAt;  ///< ISO 8601, UTC
    double seconds = 0.0;   ///< the whole run, builds included
    std::vector<LabSummary> labs;
    std::vector<TestResult> tests;

    double score() const;
    double maxScore() const;
};

} // namespace mc::grade
