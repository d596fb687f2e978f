#include "result.h"

#include <ctime>

namespace mc::grade {

std::string isoTimeNow() {
    std::time_t t = std::time(nullptr);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
    return buf;
}

const char* visibilityName(Visibility v) {
    switch (v) {
    case Visibility::Visible:
        return "visible";
    case Visibility::Hidden:
        return "hidden";
    case Visibility::AfterDueDate:
        return "after_due_date";
    case Visibility::AfterPublished:
        return "after_published";
    }
    return "visible";
}

const char* statusName(Status s) {
    switch (s) {
    case Status::Passed:
        return "passed";
    case Status::Failed:
        return "failed";
    case Status::NotImplemented:
        return "not implemented";
    case Status::Error:
        return "error";
    }
    return "error";
}

double GradeReport::score() const {
    double s = 0.0;
    for (const TestResult& t : tests)
        s += t.score;
    return s;
}

double GradeReport::maxScore() const {
    double s = 0.0;
    for (const TestResult& t : tests)
        s += t.maxScore;
    return s;
}

} // namespace mc::grade
