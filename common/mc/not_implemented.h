// The exception a lab skeleton's TODO function throws until the student writes it.
//
// The lab drivers catch it and say which function is missing; the autograder reports the test
// as "not implemented" with 0 points instead of treating it as a crash.
#pragma once

#include <stdexcept>
#include <string>

namespace mc {

class NotImplemented : public std::logic_error {
public:
    explicit NotImplemented(const std::string& function)
        : std::logic_error(function + " is not implemented yet"), function_(function) {}
    const std::string& function() const { return function_; }

private:
    std::string function_;
};

} // namespace mc
