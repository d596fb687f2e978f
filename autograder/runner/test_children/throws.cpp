// Throws what argv[1] says: "not_implemented" (mc::NotImplemented), "exception"
// (std::runtime_error), or "int" (not a std::exception at all).
#include "channel.h"
#include "mc/not_implemented.h"

#include <stdexcept>
#include <string>

int main(int argc, char** argv) {
    return mc::grade::runProbe(argc, argv, [](const mc::grade::ProbeArgs& args, auto&) {
        const std::string& what = args.args.at(0);
        if (what == "not_implemented") throw mc::NotImplemented("lab1::sampleDisc");
        if (what == "exception") throw std::runtime_error("radius must be positive");
        throw 42;
    });
}
