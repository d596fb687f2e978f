// The tests of each lab, registered by lab name in core/registry.cpp's labTests().
#pragma once

#include "core/lab_test.h"

#include <vector>

namespace mc::grade {

std::vector<TestDefinition> lab01Tests();
std::vector<TestDefinition> lab02Tests();
std::vector<TestDefinition> lab03Tests();
std::vector<TestDefinition> lab04Tests();
std::vector<TestDefinition> lab05Tests();
std::vector<TestDefinition> lab06Tests();

} // namespace mc::grade
