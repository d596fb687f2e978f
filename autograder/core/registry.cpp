#include "core/lab_test.h"
#include "labs/judges.h"

namespace mc::grade {

const std::vector<TestDefinition>& labTests(const std::string& lab) {
    static const std::vector<TestDefinition> none;
    static const std::vector<TestDefinition> lab01 = lab01Tests();
    static const std::vector<TestDefinition> lab02 = lab02Tests();
    if (lab == "01_integrate") return lab01;
    if (lab == "02_stratify") return lab02;
    return none;
}

} // namespace mc::grade
