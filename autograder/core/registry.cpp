#include "core/lab_registry.h"

#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>

namespace mc::grade {

namespace {

struct Registry {
    std::mutex mutex;
    std::map<std::string, LabTestsFactory> factories;
    std::map<std::string, std::vector<TestDefinition>> made; ///< each lab's tests, made once
};

// Constructed on first use, so registrations from any translation unit find it ready.
Registry& registry() {
    static Registry r;
    return r;
}

} // namespace

bool registerLabTests(const char* lab, LabTestsFactory factory) {
    Registry& r = registry();
    std::lock_guard<std::mutex> lock(r.mutex);
    if (!r.factories.emplace(lab, factory).second) {
        std::fprintf(stderr,
                     "mclab: two judges register the tests of lab %s; each lab's "
                     "MCLAB_REGISTER_LAB must appear once, in its own judge\n",
                     lab);
        std::abort();
    }
    return true;
}

std::vector<std::string> registeredLabs() {
    Registry& r = registry();
    std::lock_guard<std::mutex> lock(r.mutex);
    std::vector<std::string> labs;
    for (const auto& entry : r.factories)
        labs.push_back(entry.first);
    return labs;
}

const std::vector<TestDefinition>& labTests(const std::string& lab) {
    static const std::vector<TestDefinition> none;
    Registry& r = registry();
    std::lock_guard<std::mutex> lock(r.mutex);
    auto made = r.made.find(lab);
    if (made != r.made.end()) return made->second;
    auto factory = r.factories.find(lab);
    if (factory == r.factories.end()) return none;
    return r.made.emplace(lab, factory->second()).first->second;
}

} // namespace mc::grade
