#include "core/lab_test.h"
#include "labs/judges.h"

namespace mc::grade {

const std::vector<TestDefinition>& labTests(const std::string& lab) {
    static const std::vector<TestDefinition> none;
    static const std::vector<TestDefinition> lab01 = lab01Tests();
    static const std::vector<TestDefinition> lab02 = lab02Tests();
    static const std::vector<TestDefinition> lab03 = lab03Tests();
    if (lab == "01_integrate") return lab01;
    if (lab == "02_stratify") return lab02;
    if (lab == "03_sampling") return lab03;
    static const std::vector<TestDefinition> lab04 = lab04Tests();
    if (lab == "04_area_light") return lab04;
    static const std::vector<TestDefinition> lab05 = lab05Tests();
    if (lab == "05_sphere_light") return lab05;
    static const std::vector<TestDefinition> lab06 = lab06Tests();
    if (lab == "06_glossy") return lab06;
    return none;
}

} // namespace mc::grade
