// A lab's grading data: which file the student edits, and each test's points, visibility and
// parameters (sample counts, thresholds). Read from the lab's manifest,
// autograder/labs/<lab>/lab.json: its tests an instructor edits without recompiling anything; its
// program and judge keys CMake reads as well (docs/adding-a-lab.md).
#pragma once

#include "result.h"

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace mc::grade {

struct TestSpec {
    std::string id;   ///< matches a test implemented in the lab's judge
    std::string name; ///< shown in reports
    double points = 1.0;
    Visibility visibility = Visibility::Visible;
    nlohmann::json params; ///< the test's own parameters, an object
    /// The student's functions this test calls itself (not through another student function),
    /// e.g. {"conePdf"}. A diagnosis of any test may blame a function only while at least one
    /// test that examines it has failed (Grader::run withholds it otherwise).
    std::vector<std::string> examines;
};

struct LabSpec {
    std::string lab; ///< folder name, e.g. "01_integrate"
    int number = 0;  ///< 1 for "01_integrate"
    std::string title;
    std::vector<std::string> studentFiles; ///< the files the student edits, e.g. "integrate.cpp"
    /// Earlier labs' files this lab's code calls, as "<lab>/<file>" (e.g.
    /// "03_sampling/sampling.cpp"). The probe links the reference solution's copy when the
    /// suite has one, so a bug in an earlier lab costs no points here (see buildProbe).
    std::vector<std::string> uses;
    /// The lab's given sources in labs/<lab>/ beside main.cpp (its integrators), compiled into
    /// the lab's program and into its probe.
    std::vector<std::string> given;
    /// Further sources compiled into the probe beside probe.cpp, as paths from the suite's root:
    /// data the probe and the judge share (the probe cases).
    std::vector<std::string> probeSources;
    double seconds = 30.0;     ///< wall-clock limit of one probe run
    double memoryMiB = 1024.0; ///< address-space limit of one probe run
    std::vector<TestSpec> tests;
};

/// Read and check `path`. Throws std::runtime_error with "<path>: <json path>: <problem>; <fix>"
/// for a missing file, bad JSON, a missing or unknown key, or a bad value.
LabSpec loadLabSpec(const std::string& path);

/// The value params[key] of a test, or a clear error naming the lab file and the test.
double paramNumber(const TestSpec& test, const char* key);
int paramInt(const TestSpec& test, const char* key);

} // namespace mc::grade
