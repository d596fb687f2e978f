// The report writers: each format is valid whatever the report holds, and says what it should.
#include "core/heatmap_svg.h"
#include "gradescope_json.h"
#include "html_report.h"
#include "junit_xml.h"
#include "mclab_catch.h"
#include "report_text.h"
#include "terminal_report.h"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <stdexcept>

using namespace mc::grade;
namespace fs = std::filesystem;

namespace {

// Everything a student could print to break a report: markup, CDATA ends, NUL, terminal escape
// sequences, invalid UTF-8 (stray bytes, a truncated sequence, a surrogate), and valid non-ASCII.
const std::string kHostile =
    std::string("</pre><script>alert(1)</script> ]]> <!-- & \"q\" 'a' ") +
    std::string("NUL:\0:", 6) + " \x1b[31mred\x1b[0m \x1b]0;pwned\x07" +
    " bad:\xff\xfe:\xc3(:\xed\xa0\x80:\xe2\x82 ok: \xc3\xa9 \xe2\x80\x94 " +
    "\xf0\x9f\x98\x80\r\nsecond line\rthird";

TestResult makeTest(const std::string& lab, const std::string& id, const std::string& name,
                    Status status, double score, double maxScore) {
    TestResult t;
    t.lab = lab;
    t.id = id;
    t.name = name;
    t.status = status;
    t.score = score;
    t.maxScore = maxScore;
    t.seconds = 0.25;
    return t;
}

GradeReport sampleReport() {
    GradeReport r;
    r.seed = 12345;
    r.familyAlpha = 1e-4;
    r.perCheckAlpha = 2.5e-6;
    r.totalChecks = 40;
    r.submission = "/autograder/submission";
    r.startedAt = "2024-05-01T12:00:00Z";
    r.seconds = 42.5;

    LabSummary lab1;
    lab1.lab = "01_integrate";
    lab1.title = "Monte Carlo integration";
    lab1.built = true;
    LabSummary lab2;
    lab2.lab = "02_sampling";
    lab2.title = "Sampling shapes";
    lab2.built = false;
    for (int line = 1; line <= 30; ++line)
        lab2.buildLog += "sampling.cpp:" + std::to_string(line) + ": error: log line " +
                         std::to_string(line) + "\n";
    r.labs = {lab1, lab2};

    TestResult pass = makeTest("01_integrate", "integrate_unbiased", "integrate() is unbiased",
                               Status::Passed, 2.0, 2.0);
    pass.summary = "mean 1.7763 vs 1.7761 at N = 4096, t = 0.41 (p = 0.68 >= \xce\xb1 = 2.5e-6)";
    pass.details = {"passed-test detail that the terminal omits"};
    pass.statisticalChecks = 1;

    TestResult fail = makeTest("01_integrate", "variance_estimate", "variance() is unbiased",
                               Status::Failed, 0.5, 2.0);
    fail.summary = "variance 0.2490 vs 0.2500 at N = 10, t = 41.2 (p = 3e-300 < \xce\xb1 = 2.5e-6)";
    fail.details = {"check 1 of 2: mean of 2000 estimates 0.2490", "expected 0.2500 \xc2\xb1 2e-4"};
    fail.diagnosis = "divides by n instead of n - 1";
    fail.reliedOn = {"lab 1: mean (reference version)"};
    fail.studentOutput = kHostile;
    fail.attachments = {{"Variance against N", "figs/variance plot.svg"},
                        {"Evil <title>", "javascript:alert(1)"}};

    TestResult todo = makeTest("01_integrate", "stratified", "stratified() reduces variance",
                               Status::NotImplemented, 0.0, 1.0);
    todo.summary = "stratified() throws NotImplemented";

    TestResult hidden =
        makeTest("01_integrate", "tiny_n", "integrate() with N = 1", Status::Passed, 1.0, 1.0);
    hidden.visibility = Visibility::Hidden;
    hidden.summary = "N = 1 gives f(u)";

    TestResult notRun =
        makeTest("02_sampling", "disk_uniform", "sampleDisk() is uniform", Status::Error, 0.0, 3.0);
    notRun.summary = "not run: the lab did not build";

    r.tests = {pass, fail, todo, hidden, notRun};
    return r;
}

fs::path tempFolder() {
    std::random_device device;
    const fs::path dir =
        fs::temp_directory_path() / ("mcgrade_report_test_" + std::to_string(device()));
    fs::create_directories(dir);
    return dir;
}

std::string readFile(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

bool contains(const std::string& haystack, const std::string& needle) {
    return haystack.find(needle) != std::string::npos;
}

std::size_t countOf(const std::string& haystack, const std::string& needle) {
    std::size_t n = 0;
    for (std::size_t at = haystack.find(needle); at != std::string::npos;
         at = haystack.find(needle, at + needle.size()))
        ++n;
    return n;
}

std::string lower(std::string s) {
    for (char& c : s)
        c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

// Strict UTF-8 validation, written independently of cleanText.
bool isValidUtf8(const std::string& s) {
    std::size_t i = 0;
    while (i < s.size()) {
        const auto c = static_cast<unsigned char>(s[i]);
        std::size_t len = c < 0x80   ? 1
                          : c < 0xC2 ? 0
                          : c < 0xE0 ? 2
                          : c < 0xF0 ? 3
                          : c < 0xF5 ? 4
                                     : 0;
        if (len == 0 || i + len > s.size()) return false;
        char32_t cp = len == 1 ? c : c & (0x7F >> len);
        for (std::size_t k = 1; k < len; ++k) {
            const auto d = static_cast<unsigned char>(s[i + k]);
            if ((d & 0xC0) != 0x80) return false;
            cp = (cp << 6) | (d & 0x3F);
        }
        const char32_t minimum[5] = {0, 0, 0x80, 0x800, 0x10000};
        if (cp < minimum[len] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
        i += len;
    }
    return true;
}

// No control character but tab, newline (and carriage return) anywhere.
bool hasOnlyTextControls(const std::string& s) {
    return std::none_of(s.begin(), s.end(), [](char ch) {
        const auto c = static_cast<unsigned char>(ch);
        return (c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7F;
    });
}

// ---- A minimal XML 1.0 well-formedness checker (elements, attributes, text, the five named
// entities and character references; no DTD, comments or CDATA, which the writer never emits).
struct XmlElement {
    std::string name;
    std::map<std::string, std::string> attributes;
    std::vector<XmlElement> children;
    std::string text;

    std::vector<const XmlElement*> all(const std::string& tag) const {
        std::vector<const XmlElement*> out;
        for (const XmlElement& c : children) {
            if (c.name == tag) out.push_back(&c);
            for (const XmlElement* d : c.all(tag))
                out.push_back(d);
        }
        return out;
    }
};

class XmlChecker {
public:
    explicit XmlChecker(const std::string& s) : s_(s) {}

    bool parse(XmlElement* root, std::string* why) {
        try {
            if (!isValidUtf8(s_)) fail("not valid UTF-8");
            if (!hasOnlyTextControls(s_)) fail("control character");
            if (s_.compare(0, 5, "<?xml") == 0) {
                const std::size_t end = s_.find("?>");
                if (end == std::string::npos) fail("unterminated XML declaration");
                i_ = end + 2;
            }
            skipSpace();
            element(root);
            skipSpace();
            if (i_ != s_.size()) fail("content after the root element");
            return true;
        } catch (const std::runtime_error& e) {
            *why = std::string(e.what()) + " at byte " + std::to_string(i_);
            return false;
        }
    }

private:
    [[noreturn]] void fail(const std::string& what) { throw std::runtime_error(what); }
    bool at(const char* lit) const { return s_.compare(i_, std::strlen(lit), lit) == 0; }
    void skipSpace() {
        while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_])))
            ++i_;
    }
    std::string name() {
        const std::size_t start = i_;
        while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) ||
                                  s_[i_] == '_' || s_[i_] == '-' || s_[i_] == ':' || s_[i_] == '.'))
            ++i_;
        if (i_ == start) fail("expected a name");
        return s_.substr(start, i_ - start);
    }
    std::string reference() { // at '&'
        const std::size_t end = s_.find(';', i_);
        if (end == std::string::npos || end - i_ > 10) fail("bad entity reference");
        const std::string ref = s_.substr(i_ + 1, end - i_ - 1);
        i_ = end + 1;
        static const std::map<std::string, std::string> named = {
            {"amp", "&"}, {"lt", "<"}, {"gt", ">"}, {"quot", "\""}, {"apos", "'"}};
        if (named.count(ref)) return named.at(ref);
        if (ref.size() > 1 && ref[0] == '#') {
            const long cp =
                ref[1] == 'x' ? std::stol(ref.substr(2), nullptr, 16) : std::stol(ref.substr(1));
            if (cp == 9 || cp == 10 || cp == 13) return std::string(1, static_cast<char>(cp));
            if (cp >= 0x20 && cp < 0x7F) return std::string(1, static_cast<char>(cp));
            fail("character reference to a character this checker does not expect");
        }
        fail("unknown entity &" + ref + ";");
    }
    void element(XmlElement* e) {
        if (!at("<")) fail("expected '<'");
        ++i_;
        e->name = name();
        for (;;) {
            skipSpace();
            if (at("/>")) {
                i_ += 2;
                return;
            }
            if (at(">")) {
                ++i_;
                break;
            }
            const std::string key = name();
            skipSpace();
            if (!at("=\"")) fail("expected =\" after attribute " + key);
            i_ += 2;
            std::string value;
            while (i_ < s_.size() && s_[i_] != '"') {
                if (s_[i_] == '<') fail("raw '<' in an attribute");
                if (s_[i_] == '&')
                    value += reference();
                else
                    value += s_[i_++];
            }
            if (i_ >= s_.size()) fail("unterminated attribute");
            ++i_;
            if (e->attributes.count(key)) fail("duplicate attribute " + key);
            e->attributes[key] = value;
        }
        for (;;) {
            if (i_ >= s_.size()) fail("unclosed <" + e->name + ">");
            if (at("</")) {
                i_ += 2;
                if (name() != e->name) fail("mismatched end tag for <" + e->name + ">");
                skipSpace();
                if (!at(">")) fail("expected '>'");
                ++i_;
                return;
            }
            if (at("<")) {
                e->children.emplace_back();
                element(&e->children.back());
            } else if (at("]]>")) {
                fail("']]>' in text");
            } else if (at("&")) {
                e->text += reference();
            } else {
                e->text += s_[i_++];
            }
        }
    }

    const std::string& s_;
    std::size_t i_ = 0;
};

// HTML tag balance: every non-void element closed in order (the <style> body skipped).
bool htmlTagsBalance(const std::string& html, std::string* why) {
    static const std::vector<std::string> voids = {"meta", "img", "br", "hr", "link", "input"};
    std::vector<std::string> stack;
    std::size_t i = 0;
    while ((i = html.find('<', i)) != std::string::npos) {
        if (html.compare(i, 2, "<!") == 0) {
            i = html.find('>', i);
            continue;
        }
        const bool closing = html.compare(i, 2, "</") == 0;
        std::size_t start = i + (closing ? 2 : 1), end = start;
        while (end < html.size() && std::isalnum(static_cast<unsigned char>(html[end])))
            ++end;
        const std::string tag = lower(html.substr(start, end - start));
        if (tag.empty()) {
            *why = "raw '<' at byte " + std::to_string(i);
            return false;
        }
        const std::size_t close = html.find('>', end);
        if (close == std::string::npos) {
            *why = "unterminated tag <" + tag;
            return false;
        }
        if (closing) {
            if (stack.empty() || stack.back() != tag) {
                *why = "</" + tag + "> does not close " + (stack.empty() ? "" : stack.back());
                return false;
            }
            stack.pop_back();
        } else if (std::find(voids.begin(), voids.end(), tag) == voids.end()) {
            stack.push_back(tag);
        }
        i = close + 1;
        if (!closing && tag == "style") i = html.find("</style>", i);
    }
    if (!stack.empty()) *why = "<" + stack.back() + "> never closed";
    return stack.empty();
}

} // namespace

// ------------------------------------------------------------------------------------------------

TEST_CASE("the test's own XML and HTML checkers reject what they should", "[report]") {
    auto wellFormed = [](const std::string& s) {
        XmlElement root;
        std::string why;
        return XmlChecker(s).parse(&root, &why);
    };
    CHECK(wellFormed("<?xml version=\"1.0\"?>\n<a x=\"1 &lt; 2\"><b/>t &amp; u</a>\n"));
    CHECK_FALSE(wellFormed("<a><b></a>"));
    CHECK_FALSE(wellFormed("<a>x < y</a>"));
    CHECK_FALSE(wellFormed("<a>]]></a>"));
    CHECK_FALSE(wellFormed("<a b=\"<\"/>"));
    CHECK_FALSE(wellFormed("<a>&nbsp;</a>"));
    CHECK_FALSE(wellFormed(std::string("<a>\0</a>", 8)));
    CHECK_FALSE(wellFormed("<a>\xff</a>"));
    CHECK_FALSE(wellFormed("<a/><b/>"));
    std::string why;
    CHECK(htmlTagsBalance("<p>a<img src=x><br></p><style>a > b {}</style>", &why));
    CHECK_FALSE(htmlTagsBalance("<p><b></p></b>", &why));
    CHECK_FALSE(htmlTagsBalance("<pre>a < b</pre>", &why));
}

TEST_CASE("cleanText keeps valid text and replaces what a report cannot carry", "[report]") {
    CHECK(cleanText("plain\ttext\nline") == "plain\ttext\nline");
    CHECK(cleanText("\xc3\xa9 \xe2\x80\x94 \xf0\x9f\x98\x80") ==
          "\xc3\xa9 \xe2\x80\x94 \xf0\x9f\x98\x80");
    CHECK(cleanText(std::string("a\0b", 3)) == "ab");
    CHECK(cleanText("\x1b[31mred") == "[31mred");
    CHECK(cleanText("a\r\nb\rc") == "a\nb\nc");
    CHECK(cleanText("\x7f\xc2\x85x") == "x"); // DEL and the C1 control NEL
    CHECK(cleanText("\xef\xbf\xbe") == "");   // U+FFFE, forbidden in XML
    const std::string fffd = "\xef\xbf\xbd";
    CHECK(cleanText("\xff") == fffd);                       // never valid
    CHECK(cleanText("\x80") == fffd);                       // stray continuation
    CHECK(cleanText("\xc0\xaf") == fffd + fffd);            // overlong '/'
    CHECK(cleanText("\xed\xa0\x80") == fffd + fffd + fffd); // surrogate: ED, then A0, 80 stray
    CHECK(cleanText("\xf4\x90\x80\x80").find("\xf4") == std::string::npos); // above U+10FFFF
    CHECK(cleanText("\xe2\x82") == fffd);                                   // truncated at the end
    CHECK(cleanText("\xe2\x82x") == fffd + "x"); // truncated before ASCII
    CHECK(isValidUtf8(cleanText(kHostile)));
    CHECK(hasOnlyTextControls(cleanText(kHostile)));
    CHECK(cleanText("") == "");
}

TEST_CASE("truncateText cuts on a character boundary and says how much it left off", "[report]") {
    CHECK(truncateText("short", 100) == "short");
    std::string s;
    for (int i = 0; i < 500; ++i)
        s += "\xc3\xa9"; // 1000 bytes of 2-byte characters
    for (std::size_t limit : {100u, 101u, 102u, 999u}) {
        const std::string t = truncateText(s, limit);
        CHECK(t.size() <= limit);
        CHECK(isValidUtf8(t));
        CHECK(contains(t, "more bytes left off"));
    }
    CHECK(isValidUtf8(truncateText(s, 7))); // too small for the note: cut only
    CHECK(truncateText(s, 7).size() <= 7);
    CHECK(firstLines("a\nb\nc\nd\n", 2, 80) == "a\nb\n\xe2\x80\xa6 (2 more lines)\n");
    CHECK(oneLine("a\nb\tc", 80) == "a b c");
    CHECK(oneLine("\xc3\xa9\xc3\xa9\xc3\xa9", 3) == "\xc3\xa9\xe2\x80\xa6");
}

TEST_CASE("number formats", "[report]") {
    CHECK(formatPoints(2.0) == "2.0");
    CHECK(formatPoints(0.25) == "0.25");
    CHECK(formatPoints(-0.0) == "0.0");
    CHECK(formatPoints(std::numeric_limits<double>::quiet_NaN()) == "0.0");
    CHECK(formatProbability(1e-4) == "1e-4");
    CHECK(formatProbability(2.5e-6) == "2.5e-6");
    CHECK(formatProbability(0.05) == "0.05");
    CHECK(formatProbability(0.0) == "0");
    CHECK(formatProbability(std::numeric_limits<double>::infinity()) == "0");
    CHECK(formatSeconds(0.0123) == "0.012 s");
    CHECK(formatSeconds(42.5) == "42.5 s");
    CHECK(formatSeconds(125.0) == "2 min 05 s");
}

TEST_CASE("labs are grouped and numbered as students know them", "[report]") {
    const GradeReport r = sampleReport();
    const std::vector<LabGroup> groups = groupByLab(r);
    REQUIRE(groups.size() == 2);
    CHECK(groups[0].number == 1);
    CHECK(groups[1].number == 2);
    CHECK(groups[0].tests.size() == 4);
    CHECK(groups[0].score == Approx(3.5));
    CHECK(groups[0].maxScore == Approx(6.0));
    CHECK(groups[1].buildFailed());
    CHECK(testNumber(groups[0], 2) == "1.3");

    // Labs without leading digits, or sharing them, are numbered by position.
    GradeReport odd;
    odd.tests = {makeTest("01_a", "x", "x", Status::Passed, 1, 1),
                 makeTest("extra", "y", "y", Status::Passed, 1, 1),
                 makeTest("01_b", "z", "z", Status::Passed, 1, 1)};
    const std::vector<LabGroup> oddGroups = groupByLab(odd);
    REQUIRE(oddGroups.size() == 3);
    CHECK(oddGroups[0].number == 1);
    CHECK(oddGroups[1].number == 2);
    CHECK(oddGroups[2].number == 3);
}

TEST_CASE("terminal report: one line a test, failures explained, the seed", "[report]") {
    const GradeReport r = sampleReport();
    const std::string plain = terminalReport(r, false);
    CHECK(contains(plain, "[ 2.0/2.0] PASS  01_integrate/integrate_unbiased  integrate() is "
                          "unbiased \xe2\x80\x94 mean 1.7763"));
    CHECK(contains(plain, "[ 0.5/2.0] FAIL  01_integrate/variance_estimate"));
    CHECK(contains(plain, "  looks like: divides by n instead of n - 1\n"));
    CHECK(contains(plain, "check 1 of 2: mean of 2000 estimates 0.2490"));
    CHECK(contains(plain, "relied on: lab 1: mean (reference version)"));
    CHECK_FALSE(contains(plain, "passed-test detail")); // details under failures only
    CHECK(contains(plain, "TODO  01_integrate/stratified"));
    CHECK(contains(plain, "integrate() with N = 1 (hidden)"));
    CHECK(contains(plain, "ERROR 02_sampling/disk_uniform"));
    CHECK(contains(plain, "01_integrate \xe2\x80\x94 Monte Carlo integration  3.5/6.0\n"));
    CHECK(contains(plain, "02_sampling \xe2\x80\x94 Sampling shapes  0.0/3.0  BUILD FAILED"));
    CHECK(contains(plain, "sampling.cpp:20: error"));
    CHECK_FALSE(contains(plain, "sampling.cpp:21: error")); // first 20 lines only
    CHECK(contains(plain, "(10 more lines)"));
    CHECK(contains(plain, "3.5/9.0  (38.9 %)"));
    CHECK(contains(plain, "reproduce with --seed 12345"));
    CHECK(contains(plain, "false-failure probability 1e-4"));
    CHECK(contains(plain, "2.5e-6 per check"));
    CHECK(contains(plain, "40 checks"));
    CHECK(contains(plain, "Run time   42.5 s"));
    CHECK(contains(plain, "| </pre><script>")); // student output shown, marked
    // The student's escape sequences never reach the terminal, colour or not.
    CHECK_FALSE(contains(plain, "\x1b"));
    CHECK(isValidUtf8(plain));
    CHECK(hasOnlyTextControls(plain));
    const std::string colored = terminalReport(r, true);
    CHECK(contains(colored, "\x1b[32mPASS"));
    CHECK_FALSE(contains(colored, "\x1b]"));
    CHECK_FALSE(contains(colored, "\x1b[31mred"));
    CHECK(isValidUtf8(colored));
}

TEST_CASE("Gradescope results.json: fields, totals, visibility", "[report]") {
    const fs::path dir = tempFolder();
    const GradeReport r = sampleReport();
    std::string error;
    REQUIRE(writeGradescopeJson((dir / "results.json").string(), r, &error));
    // Nothing but the file itself is left in the folder.
    CHECK(std::distance(fs::directory_iterator(dir), fs::directory_iterator()) == 1);
    const std::string text = readFile(dir / "results.json");
    CHECK(isValidUtf8(text));
    const nlohmann::json j = nlohmann::json::parse(text); // throws on invalid JSON or UTF-8

    CHECK(j.at("score").get<double>() == Approx(3.5));
    CHECK(j.at("execution_time").get<long>() == 43);
    CHECK(j.at("visibility") == "visible");
    CHECK(j.at("stdout_visibility") == "hidden");
    const std::string output = j.at("output");
    CHECK(contains(output, "--seed 12345"));
    CHECK(contains(output, "1e-4"));
    CHECK(contains(output, "2.5e-6"));
    CHECK(contains(output, "02_sampling did not build"));
    CHECK(contains(output, "sampling.cpp:1: error"));

    const nlohmann::json& tests = j.at("tests");
    REQUIRE(tests.size() == r.tests.size());
    double maxSum = 0.0, scoreSum = 0.0;
    for (const nlohmann::json& t : tests) {
        for (const char* field : {"score", "max_score", "status", "name", "number", "output",
                                  "output_format", "tags", "visibility"})
            CHECK(t.contains(field));
        CHECK((t.at("status") == "passed" || t.at("status") == "failed"));
        CHECK(t.at("output_format") == "text");
        scoreSum += t.at("score").get<double>();
        maxSum += t.at("max_score").get<double>();
    }
    CHECK(scoreSum == Approx(j.at("score").get<double>()));
    CHECK(maxSum == Approx(9.0));
    CHECK(tests[0].at("number") == "1.1");
    CHECK(tests[1].at("number") == "1.2");
    CHECK(tests[4].at("number") == "2.1");
    CHECK(tests[0].at("status") == "passed");
    CHECK(tests[2].at("status") == "failed"); // not implemented
    CHECK(tests[4].at("status") == "failed"); // error
    CHECK(tests[3].at("visibility") == "hidden");
    CHECK(tests[0].at("visibility") == "visible");
    CHECK(tests[1].at("tags") == nlohmann::json::array({"01_integrate"}));
    const std::string failedOutput = tests[1].at("output");
    CHECK(contains(failedOutput, "variance 0.2490"));
    CHECK(contains(failedOutput, "check 1 of 2"));
    CHECK(contains(failedOutput, "Looks like: divides by n instead of n - 1"));
    CHECK(contains(failedOutput, "Relied on: lab 1: mean"));
    CHECK(contains(failedOutput, "</pre><script>"));        // as text: JSON needs no escaping
    CHECK(contains(failedOutput, "\xc3\xa9 \xe2\x80\x94")); // valid UTF-8 kept
    CHECK(contains(failedOutput, "\xef\xbf\xbd"));          // invalid replaced
    CHECK_FALSE(contains(failedOutput, std::string(1, '\0')));
    CHECK_FALSE(contains(failedOutput, "\x1b"));
    fs::remove_all(dir);
}

TEST_CASE("JUnit XML is well-formed and its counts match its test cases", "[report]") {
    const fs::path dir = tempFolder();
    const GradeReport r = sampleReport();
    std::string error;
    REQUIRE(writeJunitXml((dir / "junit.xml").string(), r, &error));
    const std::string text = readFile(dir / "junit.xml");
    XmlElement root;
    std::string why;
    REQUIRE(XmlChecker(text).parse(&root, &why));
    INFO(why);
    CHECK(root.name == "testsuites");

    const auto suites = root.all("testsuite");
    REQUIRE(suites.size() == 2);
    int total = 0, failures = 0, errors = 0;
    for (const XmlElement* suite : suites) {
        const auto cases = suite->all("testcase");
        CHECK(std::stoi(suite->attributes.at("tests")) == static_cast<int>(cases.size()));
        CHECK(std::stoi(suite->attributes.at("failures")) ==
              static_cast<int>(suite->all("failure").size()));
        CHECK(std::stoi(suite->attributes.at("errors")) ==
              static_cast<int>(suite->all("error").size()));
        for (const XmlElement* c : cases)
            CHECK(c->attributes.at("classname") == suite->attributes.at("name"));
        total += static_cast<int>(cases.size());
        failures += static_cast<int>(suite->all("failure").size());
        errors += static_cast<int>(suite->all("error").size());
    }
    CHECK(std::stoi(root.attributes.at("tests")) == total);
    CHECK(std::stoi(root.attributes.at("failures")) == failures);
    CHECK(std::stoi(root.attributes.at("errors")) == errors);
    CHECK(total == 6);    // five tests and lab 2's build
    CHECK(failures == 1); // variance_estimate
    CHECK(errors == 3);   // stratified (not implemented), disk_uniform, lab 2's build

    const XmlElement* failed = suites[0]->all("testcase")[1];
    CHECK(failed->attributes.at("name") == "variance_estimate");
    CHECK(failed->attributes.at("time") == "0.250");
    const XmlElement* failure = failed->all("failure").at(0);
    CHECK(contains(failure->attributes.at("message"), "variance 0.2490"));
    CHECK(contains(failure->text, "looks like: divides by n instead of n - 1"));
    const std::string out = failed->all("system-out").at(0)->text;
    CHECK(contains(out, "</pre><script>alert(1)</script> ]]>")); // escaped, read back intact
    CHECK(contains(out, "second line\nthird"));
    CHECK(suites[0]->all("testcase")[2]->all("error").at(0)->attributes.at("type") ==
          "not implemented");
    const auto labTwo = suites[1]->all("testcase");
    CHECK(labTwo[0]->attributes.at("name") == "build");
    CHECK(contains(labTwo[0]->all("error").at(0)->text, "sampling.cpp:30: error"));
    fs::remove_all(dir);
}

TEST_CASE("HTML report escapes what the student wrote and shows the figures", "[report]") {
    const fs::path dir = tempFolder();
    const GradeReport r = sampleReport();
    std::string error;
    REQUIRE(writeHtmlReport((dir / "report.html").string(), r, &error));
    const std::string html = readFile(dir / "report.html");
    CHECK(isValidUtf8(html));
    CHECK(hasOnlyTextControls(html));
    std::string why;
    CHECK(htmlTagsBalance(html, &why));
    INFO(why);
    CHECK_FALSE(contains(lower(html), "<script"));
    CHECK(contains(html, "&lt;/pre&gt;&lt;script&gt;alert(1)&lt;/script&gt; ]]&gt;"));
    CHECK(countOf(html, "<pre") == countOf(html, "</pre>"));
    CHECK(contains(html, "Content-Security-Policy"));
    CHECK_FALSE(contains(html, "src=\"http"));
    CHECK_FALSE(contains(html, "href=\"http"));
    CHECK(contains(html, "<img src=\"figs/variance%20plot.svg\" alt=\"Variance against N\""));
    CHECK(contains(html, "<figcaption>Variance against N</figcaption>"));
    CHECK(contains(html, "src=\"javascript%3Aalert%281%29\""));
    CHECK(contains(html, "alt=\"Evil &lt;title&gt;\""));
    CHECK(contains(html, "--seed 12345"));
    CHECK(contains(html, "1e-4"));
    CHECK(contains(html, "/autograder/submission"));
    CHECK(contains(html, "<strong>Looks like:</strong> divides by n instead of n - 1"));
    CHECK(contains(html, "This lab did not build."));
    CHECK(contains(html, "sampling.cpp:30: error"));
    CHECK(contains(html, "<span class=\"badge\">hidden</span>"));
    CHECK(contains(html, "<span class=\"points\">3.5</span>"));
    fs::remove_all(dir);
}

TEST_CASE("every writer is total: empty, odd and huge reports give valid files", "[report]") {
    const fs::path dir = tempFolder();
    std::vector<GradeReport> reports;
    reports.emplace_back(); // nothing at all

    GradeReport noTests; // labs that never ran, one without a log
    LabSummary broken;
    broken.lab = "03_lights";
    broken.built = false;
    LabSummary empty;
    empty.lab = "04_paths";
    empty.built = true;
    empty.maxScore = 5.0;
    noTests.labs = {broken, empty};
    reports.push_back(noTests);

    GradeReport hostile = sampleReport(); // hostile text and huge strings in every field
    hostile.submission = kHostile;
    hostile.seconds = std::numeric_limits<double>::infinity();
    hostile.perCheckAlpha = std::numeric_limits<double>::quiet_NaN();
    hostile.labs[1].buildLog = kHostile + std::string(200000, 'x');
    for (TestResult& t : hostile.tests) {
        t.lab = kHostile;
        t.id = kHostile;
        t.name = kHostile;
        t.summary = kHostile + std::string(10000, 's');
        t.details = {kHostile, std::string(5000, '<')};
        t.diagnosis = kHostile;
        t.studentOutput = kHostile + std::string(1 << 20, '&');
        t.attachments = {{kHostile, kHostile}};
        t.score = std::numeric_limits<double>::quiet_NaN();
        t.seconds = -std::numeric_limits<double>::infinity();
    }
    reports.push_back(hostile);

    for (std::size_t k = 0; k < reports.size(); ++k) {
        INFO("report " << k);
        const GradeReport& r = reports[k];
        std::string error;
        REQUIRE(writeGradescopeJson((dir / "results.json").string(), r, &error));
        REQUIRE(writeJunitXml((dir / "junit.xml").string(), r, &error));
        REQUIRE(writeHtmlReport((dir / "report.html").string(), r, &error));

        const nlohmann::json j = nlohmann::json::parse(readFile(dir / "results.json"));
        CHECK(j.at("score").is_number());
        CHECK(j.at("execution_time").is_number());
        CHECK(j.at("tests").size() == r.tests.size());
        for (const nlohmann::json& t : j.at("tests")) {
            CHECK(t.at("score").is_number());
            CHECK(t.at("output").get<std::string>().size() <= kGradescopeTestOutputBytes);
        }

        XmlElement root;
        std::string why;
        CHECK(XmlChecker(readFile(dir / "junit.xml")).parse(&root, &why));
        INFO(why);

        const std::string html = readFile(dir / "report.html");
        CHECK(isValidUtf8(html));
        CHECK(hasOnlyTextControls(html));
        CHECK_FALSE(contains(lower(html), "<script"));
        CHECK(htmlTagsBalance(html, &why));
        CHECK(html.size() < 3u * 1024 * 1024); // huge output is cut, not copied whole

        const std::string terminal = terminalReport(r, true);
        CHECK(isValidUtf8(terminal));
        CHECK_FALSE(contains(terminal, "\x1b]"));
        CHECK(terminal.size() < 200u * 1024);
        CHECK(contains(terminal, "--seed"));
    }
    CHECK(contains(terminalReport(reports[0], false), "No labs were graded."));
    CHECK(contains(terminalReport(reports[1], false), "(the build wrote no log)"));
    fs::remove_all(dir);
}

TEST_CASE("a writer that cannot write says where and why", "[report]") {
    const GradeReport r = sampleReport();
    const std::string path = "/nonexistent-folder-for-mcgrade/results.json";
    std::string error;
    CHECK_FALSE(writeGradescopeJson(path, r, &error));
    CHECK(contains(error, path));
    error.clear();
    CHECK_FALSE(writeJunitXml(path, r, &error));
    CHECK(contains(error, path));
    error.clear();
    CHECK_FALSE(writeHtmlReport(path, r, &error));
    CHECK(contains(error, path));
}

TEST_CASE("heat-map SVG: well-formed, one cell a value, shared scale, no data and bad input",
          "[report][heatmap]") {
    HeatMapFigure f;
    f.title = "disc <sampler> & \"density\"";
    f.x0 = -1;
    f.x1 = 1;
    f.y0 = -1;
    f.y1 = 1;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    f.maps.push_back({"observed", 3, 2, {0.0, 1.0, 2.0, 3.0, nan, 4.0}});
    f.maps.push_back({"expected", 3, 2, {1.0, 1.0, 1.0, 1.0, 1.0, 1.0}});
    f.points = {0.1, 0.2, nan, 0.5, 5.0, -5.0};
    f.outline = unitCircleOutline(16);
    const std::string svg = heatMapSvg(f);
    XmlElement root;
    std::string why;
    REQUIRE(XmlChecker(svg).parse(&root, &why));
    INFO(why);
    CHECK(root.name == "svg");
    CHECK_FALSE(contains(lower(svg), "<script"));
    CHECK_FALSE(contains(svg, "href"));
    CHECK(contains(svg, "disc &lt;sampler&gt; &amp; &quot;density&quot;"));
    // 12 cells, 32 colour-scale steps and the background; the NaN cell hatched.
    CHECK(countOf(svg, "<rect") == 12 + 32 + 1 + 1 + 1); // + pattern tile + points frame
    CHECK(countOf(svg, "url(#nodata)") == 1);
    // The largest value (4) is the top of the shared scale: drawn in the ramp's last colour.
    CHECK(contains(svg, ">4</text>"));
    CHECK(countOf(svg, "fill=\"#fde725\"") == 1);
    // Two finite points (the one outside the rectangle drawn at its edge), the NaN one skipped.
    CHECK(countOf(svg, "<circle") == 2);
    CHECK(countOf(svg, "<polygon") == 3);

    HeatMapFigure bad = f;
    bad.maps[0].values.pop_back();
    CHECK_THROWS_AS(heatMapSvg(bad), std::invalid_argument);
    bad = f;
    bad.x1 = bad.x0;
    CHECK_THROWS_AS(heatMapSvg(bad), std::invalid_argument);
    const std::string emptySvg = heatMapSvg(HeatMapFigure{});
    XmlElement emptyRoot;
    CHECK(XmlChecker(emptySvg).parse(&emptyRoot, &why));
    INFO(why);
}

TEST_CASE("a results file is written past links planted beside it, never through them",
          "[report]") {
    const fs::path dir = tempFolder();
    const fs::path victim = dir / "victim.txt";
    { std::ofstream(victim) << "untouched\n"; }
    // The old way's temporary name, and the results file itself, as links to another file.
    fs::create_symlink(victim, dir / "results.json.tmp");
    fs::create_symlink(victim, dir / "results.json");
    std::string error;
    REQUIRE(writeGradescopeJson((dir / "results.json").string(), sampleReport(), &error));
    CHECK(readFile(victim) == "untouched\n");
    CHECK_FALSE(fs::is_symlink(dir / "results.json"));
    CHECK(nlohmann::json::parse(readFile(dir / "results.json")).contains("tests"));
}

TEST_CASE("terminal report: the verdict first, passed checks and passed tests on request",
          "[report]") {
    GradeReport r = sampleReport();
    TestResult failed;
    failed.lab = "01_integrate";
    failed.id = "many_checks";
    failed.name = "a test of several checks";
    failed.maxScore = 1.0;
    failed.status = Status::Failed;
    failed.summary = "one check failed";
    failed.details = {"ok    first check passed", "FAIL  second check failed",
                      "      n = 10: a figure line", "ok    third check passed"};
    failed.diagnosis = "the mistake it looks like";
    failed.reliedOn = {"lab 9: a shared file (the reference's)"};
    r.tests.push_back(failed);
    r.tests.push_back(failed);
    r.tests.back().id = "many_checks_again";

    const std::string plain = terminalReport(r, false);
    // The diagnosis comes before the checks; passed checks are counted, not listed.
    const std::size_t diagnosis = plain.find("looks like: the mistake it looks like");
    REQUIRE(diagnosis != std::string::npos);
    CHECK(diagnosis < plain.find("FAIL  second check failed"));
    CHECK_FALSE(contains(plain, "first check passed"));
    CHECK(contains(plain, "FAIL  second check failed  [0 more failing, 2 passed: --verbose]"));
    // What a lab's tests relied on is said once for the lab.
    const std::string relied = "relied on: lab 9: a shared file";
    CHECK(plain.find(relied) != std::string::npos);
    CHECK(plain.find(relied) == plain.rfind(relied));

    TerminalOptions verbose;
    verbose.verbose = true;
    const std::string all = terminalReport(r, verbose);
    CHECK(contains(all, "ok    first check passed"));
    CHECK(contains(all, "ok    third check passed"));
    CHECK(contains(all, "n = 10: a figure line"));

    TerminalOptions failures;
    failures.failuresOnly = true;
    const std::string onlyFailures = terminalReport(r, failures);
    CHECK_FALSE(contains(onlyFailures, "PASS  01_integrate/integrate_unbiased"));
    CHECK(contains(onlyFailures, "FAIL  01_integrate/many_checks"));
    CHECK(contains(onlyFailures, " not shown (--failures)"));
    CHECK(contains(onlyFailures, "Total"));
}

TEST_CASE("HTML report shows an image test's three pictures side by side, click to enlarge",
          "[report]") {
    GradeReport r = sampleReport();
    TestResult t =
        makeTest("04_area_light", "quad_image", "the quad light's image", Status::Failed, 0.0, 3.0);
    t.attachments = {
        {"quad: your image", "figs/04_area_light_quad_image_quad_student.png"},
        {"quad: reference", "figs/04_area_light_quad_image_quad_reference.png"},
        {"quad: z (blue below, red above)", "figs/04_area_light_quad_image_quad_z.png"},
        // Not a triple (no z picture): shown as an ordinary figure.
        {"disc: your image", "figs/04_area_light_quad_image_disc_student.png"},
        {"disc: reference", "figs/04_area_light_quad_image_disc_reference.png"}};
    r.tests.push_back(t);
    const std::string html = htmlReport(r);
    std::string why;
    CHECK(htmlTagsBalance(html, &why));
    INFO(why);
    CHECK(countOf(html, "<div class=\"panels\">") == 1);
    CHECK(countOf(html, "class=\"zoom\"") == 1);
    // Each panel links to the overlay, which links back to the test and holds the same three.
    const std::size_t panels = html.find("<div class=\"panels\">");
    const std::size_t zoom = html.find("<a class=\"zoom\" id=\"");
    REQUIRE(panels != std::string::npos);
    REQUIRE(zoom != std::string::npos);
    const std::size_t idStart = zoom + std::string("<a class=\"zoom\" id=\"").size();
    const std::string id = html.substr(idStart, html.find('"', idStart) - idStart);
    CHECK(countOf(html, "href=\"#" + id + "\" title=\"click to enlarge\"") == 3);
    for (const char* file : {"quad_student.png", "quad_reference.png", "quad_z.png"})
        CHECK(countOf(html, std::string("src=\"figs/04_area_light_quad_image_") + file + "\"") ==
              2);
    CHECK(html.find("quad_student.png") > panels);
    CHECK(html.find("quad_z.png") < zoom);
    // The incomplete pair stays among the ordinary figures.
    CHECK(contains(html, "<figure><a href=\"figs/04_area_light_quad_image_disc_student.png\">"));
    CHECK(contains(html, ".zoom:target"));
    CHECK_FALSE(contains(lower(html), "<script"));
}

TEST_CASE("Gradescope output: the diagnosis survives a long list of checks", "[report]") {
    GradeReport r = sampleReport();
    TestResult t = makeTest("04_area_light", "stress", "stress", Status::Failed, 0.0, 2.0);
    t.summary = "wrong or not finite at an extreme";
    t.diagnosis = "lights emit from their back side only";
    for (int i = 0; i < 400; ++i)
        t.details.push_back("FAIL  case " + std::to_string(i) + ": R mean 0 vs 0.2");
    r.tests = {t};
    const nlohmann::json j = nlohmann::json::parse(gradescopeJson(r));
    const std::string out = j.at("tests").at(0).at("output");
    CHECK(contains(out, "more bytes left off")); // the checks were cut
    CHECK(contains(out, "Looks like: lights emit from their back side only"));
    CHECK(out.find("Looks like") < out.find("FAIL  case 0"));
}
