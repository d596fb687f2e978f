// mclab's tests are written once, for Catch2 3 and Catch2 2 alike: every test file includes this
// header instead of Catch2's own. CMake's target mclab_catch2 (top-level CMakeLists.txt) puts
// this folder on the include path, links Catch2::Catch2WithMain (3) or Catch2::Catch2 (2), and
// sets MCLAB_CATCH2_MAJOR to the version it found.
//
// What the tests use, in both versions: the test macros (TEST_CASE, SECTION, CHECK, REQUIRE,
// CHECK_THAT, CHECK_THROWS_WITH, INFO, ...), Approx, and the matchers WithinRel, StartsWith,
// EndsWith and, for strings, Catch::Contains. Catch2 2 names two of them in ways Catch2 3 dropped,
// and this header brings them back there:
//   - Approx at global scope (Catch2 3: Catch::Approx);
//   - the string matchers as Catch::Contains, Catch::StartsWith, Catch::EndsWith (Catch2 3:
//     Catch::Matchers::ContainsSubstring, Catch::Matchers::StartsWith, ...EndsWith).
// So a test may write Catch::Contains("text"), never Catch::Matchers::Contains("text"), which in
// Catch2 3 is the matcher of a range's element.
//
// main(): a file that defines CATCH_CONFIG_MAIN before including this header gets Catch2 2's
// main(); with Catch2 3 the define does nothing and main() comes from Catch2::Catch2WithMain.
#ifndef MCLAB_TESTS_CATCH_H
#define MCLAB_TESTS_CATCH_H

#if !defined(MCLAB_CATCH2_MAJOR)
#error "mclab_catch.h: MCLAB_CATCH2_MAJOR is not set; link the CMake target mclab_catch2"
#elif MCLAB_CATCH2_MAJOR >= 3

#include <catch2/catch_approx.hpp>
#include <catch2/catch_test_macros.hpp>
#include <catch2/matchers/catch_matchers_floating_point.hpp>
#include <catch2/matchers/catch_matchers_string.hpp>
// Catch2 2's single header also brought in much of the standard library, and tests written for
// it may use std::isnan and friends without including <cmath>: so does this header.
#include <cmath>
#include <string>

using Catch::Approx;

namespace Catch {
using Matchers::EndsWith;
using Matchers::StartsWith;

// Catch2 2's string matcher Contains(text): the text occurs in the string.
inline Matchers::StringContainsMatcher
Contains(const std::string& text, CaseSensitive caseSensitivity = CaseSensitive::Yes) {
    return Matchers::ContainsSubstring(text, caseSensitivity);
}
} // namespace Catch

#else

#include <catch2/catch.hpp>

#endif

#endif
