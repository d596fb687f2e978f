#include "diagnosis_rule.h"

#include <algorithm>
#include <cctype>

namespace mc::grade {

namespace {

bool identifierChar(char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
}

// Whether `text` holds `name` as a whole identifier ("integrate" is not in "integrateStratified").
bool namesIdentifier(const std::string& text, const std::string& name) {
    for (std::size_t at = text.find(name); at != std::string::npos; at = text.find(name, at + 1)) {
        const bool before = at > 0 && identifierChar(text[at - 1]);
        const bool after = at + name.size() < text.size() && identifierChar(text[at + name.size()]);
        if (!before && !after) return true;
    }
    return false;
}

} // namespace

std::vector<std::string> unfoundedBlame(const std::string& diagnosis, const LabSpec& spec,
                                        const std::vector<const TestResult*>& results) {
    std::vector<std::string> unfounded;
    if (diagnosis.empty()) return unfounded;
    for (const TestSpec& test : spec.tests)
        for (const std::string& function : test.examines) {
            if (std::find(unfounded.begin(), unfounded.end(), function) != unfounded.end() ||
                !namesIdentifier(diagnosis, function))
                continue;
            bool examined = false, allPassed = true;
            for (const TestSpec& other : spec.tests) {
                if (std::find(other.examines.begin(), other.examines.end(), function) ==
                    other.examines.end())
                    continue;
                const auto result =
                    std::find_if(results.begin(), results.end(),
                                 [&](const TestResult* r) { return r->id == other.id; });
                if (result == results.end()) continue; // not run (--test): no evidence either way
                examined = true;
                allPassed = allPassed && (*result)->status == Status::Passed;
            }
            if (examined && allPassed) unfounded.push_back(function);
        }
    return unfounded;
}

void withholdUnfoundedDiagnoses(const LabSpec& spec, const std::vector<TestResult*>& results) {
    const std::vector<const TestResult*> judged(results.begin(), results.end());
    for (TestResult* r : results) // statuses alone decide, so clearing one changes no other
        if (!unfoundedBlame(r->diagnosis, spec, judged).empty()) r->diagnosis.clear();
}

} // namespace mc::grade
