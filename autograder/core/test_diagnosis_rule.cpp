// A diagnosis may blame a student function only while some test that examines it has failed.
#include "core/diagnosis_rule.h"
#include "mclab_catch.h"

using namespace mc::grade;

namespace {

LabSpec lab() {
    LabSpec spec;
    spec.lab = "05_sphere_light";
    for (const auto& [id, examines] : std::vector<std::pair<std::string, std::vector<std::string>>>{
             {"closed_form", {"sphereLightNaive", "sphereLightCone"}},
             {"cone_distribution", {"squareToCone"}},
             {"cone_pdf", {"conePdf"}},
             {"stress", {"sphereLightNaive", "sphereLightCone"}}}) {
        TestSpec t;
        t.id = id;
        t.examines = examines;
        spec.tests.push_back(t);
    }
    return spec;
}

TestResult result(const std::string& id, Status status, const std::string& diagnosis = "") {
    TestResult r;
    r.id = id;
    r.status = status;
    r.diagnosis = diagnosis;
    return r;
}

} // namespace

TEST_CASE("diagnosis rule: blame needs a failed test of the function", "[diagnosis_rule]") {
    const LabSpec spec = lab();
    TestResult closed = result("closed_form", Status::Failed,
                               "squareToCone() points its directions about the wrong axis");
    TestResult cone = result("cone_distribution", Status::Passed);
    TestResult pdf = result("cone_pdf", Status::Passed);
    TestResult stress =
        result("stress", Status::Failed, "sphereLightCone() is NaN with the axis on +y");
    const std::vector<const TestResult*> all{&closed, &cone, &pdf, &stress};

    CHECK(unfoundedBlame(closed.diagnosis, spec, all) == std::vector<std::string>{"squareToCone"});
    CHECK(unfoundedBlame(stress.diagnosis, spec, all).empty()); // its own tests failed
    // A function's name inside a longer identifier is not that function.
    CHECK(unfoundedBlame("conePdfTable is off", spec, all).empty());
    CHECK(unfoundedBlame("conePdf() is off", spec, all) == std::vector<std::string>{"conePdf"});

    withholdUnfoundedDiagnoses(spec, {&closed, &cone, &pdf, &stress});
    CHECK(closed.diagnosis.empty());
    CHECK(stress.diagnosis == "sphereLightCone() is NaN with the axis on +y");

    // Once the function's own test fails, the same diagnosis stands.
    TestResult closedAgain = result("closed_form", Status::Failed,
                                    "squareToCone() points its directions about the wrong axis");
    TestResult coneFailed = result("cone_distribution", Status::Failed);
    withholdUnfoundedDiagnoses(spec, {&closedAgain, &coneFailed, &pdf, &stress});
    CHECK_FALSE(closedAgain.diagnosis.empty());
}

TEST_CASE("diagnosis rule: a test that did not run is no evidence either way", "[diagnosis_rule]") {
    const LabSpec spec = lab();
    // --test closed_form alone: cone_distribution was not run, so the name stands.
    TestResult closed = result("closed_form", Status::Failed, "squareToCone() is off");
    withholdUnfoundedDiagnoses(spec, {&closed});
    CHECK(closed.diagnosis == "squareToCone() is off");
}

TEST_CASE("diagnosis rule: a mistake another test's results contradict is not named",
          "[diagnosis_rule]") {
    const LabSpec spec = lab();
    // stress names a mistake whose prediction closed_form evaluated at every case and found off.
    TestResult closed = result("closed_form", Status::Failed);
    closed.ruledOut = {{"sphereLightCone", "the cone's pdf without its 2π"}};
    TestResult stress = result("stress", Status::Failed,
                               "the cone's pdf without its 2π: every value 2π times too large");
    stress.details = {"case a: off", "diagnosis: " + stress.diagnosis + "; fits every case"};
    const std::vector<std::string> stressExamines = {"sphereLightNaive", "sphereLightCone"};
    CHECK(contradictingTest(stress.diagnosis, "stress", stressExamines, {&closed, &stress}) ==
          "closed_form");
    // A test's own ruledOut is no evidence against its own name, and other names are untouched.
    CHECK(contradictingTest(stress.diagnosis, "closed_form", stressExamines, {&closed, &stress})
              .empty());
    CHECK(contradictingTest("squareToCone() is off", "stress", stressExamines, {&closed, &stress})
              .empty());
    // The same mistake ruled out in another function is no evidence against it in this one.
    CHECK(contradictingTest(stress.diagnosis, "stress", {"sphereLightNaive"}, {&closed, &stress})
              .empty());

    withholdUnfoundedDiagnoses(spec, {&closed, &stress});
    CHECK(stress.diagnosis.empty());
    REQUIRE(stress.details.size() == 2);
    CHECK(stress.details[0] == "case a: off");
    CHECK(stress.details[1] == "no diagnosis: \"the cone's pdf without its 2π: every value 2π "
                               "times too large\" fits here, but closed_form's results do not "
                               "fit that mistake");

    // Without the contradicting evidence, the name stands.
    TestResult stressAlone = result("stress", Status::Failed, "the cone's pdf without its 2π");
    withholdUnfoundedDiagnoses(spec, {&stressAlone});
    CHECK(stressAlone.diagnosis == "the cone's pdf without its 2π");
}
