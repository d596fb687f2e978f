// A diagnosis ("looks like: ...") names a mistake in a student function only on evidence: never
// in a function all of whose own tests passed, and never a mistake another test's results
// contradict. Each test's lab.json entry lists the functions it examines; a function whose every
// examining test passed is not to be blamed by any test. A test that predicted a mistake's
// statistic and found it does not fit lists the mistake in its result's ruledOut.
#pragma once

#include "lab_spec.h"
#include "result.h"

#include <string>
#include <vector>

namespace mc::grade {

/// The functions `diagnosis` names (as whole identifiers) that some test of `spec` examines and
/// every such test passed in `results` (the lab's results, any order).
std::vector<std::string> unfoundedBlame(const std::string& diagnosis, const LabSpec& spec,
                                        const std::vector<const TestResult*>& results);

/// The id of a test among `results`, other than `testId` (the one diagnosing, which examines
/// `examines`), whose ruledOut holds the beginning of `diagnosis` in one of those functions; ""
/// when there is none.
std::string contradictingTest(const std::string& diagnosis, const std::string& testId,
                              const std::vector<std::string>& examines,
                              const std::vector<const TestResult*>& results);

/// Clears every diagnosis among `results` (one lab's) that names a function unfoundedBlame
/// returns for it, or that another test contradicts; the detail line that stated it says why it
/// is withheld instead. The test's failing checks still say what is wrong, in numbers.
void withholdUnfoundedDiagnoses(const LabSpec& spec, const std::vector<TestResult*>& results);

} // namespace mc::grade
