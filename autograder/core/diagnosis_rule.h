// A diagnosis ("looks like: ...") names a mistake in a student function only on evidence: never
// in a function all of whose own tests passed. Each test's lab.json entry lists the functions it
// examines; a function whose every examining test passed is not to be blamed by any test.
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

/// Clears every diagnosis among `results` (one lab's) that names a function unfoundedBlame
/// returns for it; the test's failing checks still say what is wrong, in numbers.
void withholdUnfoundedDiagnoses(const LabSpec& spec, const std::vector<TestResult*>& results);

} // namespace mc::grade
