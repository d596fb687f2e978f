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

std::string contradictingTest(const std::string& diagnosis, const std::string& testId,
                              const std::vector<std::string>& examines,
                              const std::vector<const TestResult*>& results) {
    if (diagnosis.empty()) return "";
    for (const TestResult* r : results)
        for (const TestResult::RuledOut& out : r->ruledOut)
            if (r->id != testId && !out.mistake.empty() &&
                diagnosis.compare(0, out.mistake.size(), out.mistake) == 0 &&
                std::find(examines.begin(), examines.end(), out.function) != examines.end())
                return r->id;
    return "";
}

namespace {

// Clears r's diagnosis; the detail line that stated it ("diagnosis: ...") says why instead.
void withhold(TestResult& r, const std::string& why) {
    const std::string stated = "diagnosis: " + r.diagnosis;
    const std::string instead = "no diagnosis: \"" + r.diagnosis + "\" " + why;
    bool replaced = false;
    for (std::string& line : r.details)
        if (line.compare(0, stated.size(), stated) == 0) {
            line = instead;
            replaced = true;
        }
    if (!replaced) r.details.push_back(instead);
    r.diagnosis.clear();
}

} // namespace

void withholdUnfoundedDiagnoses(const LabSpec& spec, const std::vector<TestResult*>& results) {
    const std::vector<const TestResult*> judged(results.begin(), results.end());
    // Statuses and ruledOut alone decide, so clearing one diagnosis changes no other verdict.
    for (TestResult* r : results) {
        const std::vector<std::string> blamed = unfoundedBlame(r->diagnosis, spec, judged);
        if (!blamed.empty()) {
            withhold(*r, "would blame " + blamed.front() + ", whose own tests passed");
            continue;
        }
        const auto test = std::find_if(spec.tests.begin(), spec.tests.end(),
                                       [&](const TestSpec& t) { return t.id == r->id; });
        const std::string against = contradictingTest(
            r->diagnosis, r->id,
            test == spec.tests.end() ? std::vector<std::string>{} : test->examines, judged);
        if (!against.empty())
            withhold(*r, "fits here, but " + against + "'s results do not fit that mistake");
    }
}

} // namespace mc::grade
