// How a lab's judge makes its tests known to the grader. Each judge registers its tests under its
// lab's folder name while the program starts (as Nori's NORI_REGISTER_CLASS does), so adding a
// lab adds a judge and its lab.json and edits no list here. The judges are built as an OBJECT
// library (mcgrade_judges): every object is linked, so no registration is dropped by the linker.
#pragma once

#include "core/lab_test.h"

#include <string>
#include <vector>

namespace mc::grade {

/// Makes the tests of one lab, in the order its judge defines them.
using LabTestsFactory = std::vector<TestDefinition> (*)();

/// Registers `factory` as the maker of lab `lab`'s tests ("04_area_light"); returns true. A second
/// registration of one lab is a build error of the suite: it prints both and aborts.
bool registerLabTests(const char* lab, LabTestsFactory factory);

/// The labs whose judges registered, sorted by name.
std::vector<std::string> registeredLabs();

} // namespace mc::grade

/// At namespace scope in a judge's .cpp: MCLAB_REGISTER_LAB("04_area_light", lab04Tests);
#define MCLAB_REGISTER_LAB(lab, factory)                                                           \
    [[maybe_unused]] static const bool mclabRegistered_##factory =                                 \
        ::mc::grade::registerLabTests(lab, factory)
