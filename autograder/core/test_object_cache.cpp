// The cache of compiled course files: a hit only for the same flags and preprocessed text, a miss
// for any change to them (a header included), and no cache at all in a folder others can write.
#include "core/object_cache.h"
#include "mclab_catch.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

using namespace mc::grade;
namespace fs = std::filesystem;

namespace {

std::string readAll(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write(const fs::path& path, const std::string& text) {
    std::ofstream(path) << text;
}

// A stand-in compiler: "-E" writes a line marker naming the source's path, the source and the
// header it names on its first line ("include NAME"); "-c" writes the preprocessed text back.
struct FakeCompiler {
    int preprocessed = 0, compiled = 0;
    ObjectCache::Run run() {
        return [this](const std::vector<std::string>& argv, const std::string& output) {
            const auto at = [&](const std::string& flag) {
                for (std::size_t i = 0; i + 1 < argv.size(); ++i)
                    if (argv[i] == flag) return argv[i + 1];
                return std::string();
            };
            if (!at("-E").empty()) {
                ++preprocessed;
                const fs::path source = at("-E");
                std::string text = readAll(source);
                std::string header;
                if (text.rfind("include ", 0) == 0)
                    header = readAll(source.parent_path() / text.substr(8, text.find('\n') - 8));
                write(output, "# 1 \"" + source.string() + "\"\n" + text + header);
                return true;
            }
            ++compiled;
            write(output, "object of " + readAll(at("-c")));
            return true;
        };
    }
};

struct Scratch {
    fs::path root;
    Scratch() {
        char name[] = "/tmp/mcgrade-cache-test-XXXXXX";
        REQUIRE(mkdtemp(name) != nullptr);
        root = name;
        fs::create_directories(root / "src");
        fs::create_directories(root / "other");
        fs::create_directories(root / "scratch");
    }
    ~Scratch() {
        std::error_code ec;
        fs::remove_all(root, ec);
    }
};

} // namespace

TEST_CASE("object cache: the same source and flags compile once", "[object_cache]") {
    Scratch s;
    write(s.root / "src" / "probe.cpp", "include lab.h\nint main() {}\n");
    write(s.root / "src" / "lab.h", "int f();\n");
    const ObjectCache cache((s.root / "cache").string());
    REQUIRE(cache.enabled());
    FakeCompiler cc;
    const std::vector<std::string> flags{"/bin/true", "-O2"};
    const std::string scratch = (s.root / "scratch").string();

    const std::string first =
        cache.object(flags, (s.root / "src" / "probe.cpp").string(), scratch, cc.run());
    REQUIRE(!first.empty());
    CHECK(cc.compiled == 1);
    CHECK(readAll(first).find("int main()") != std::string::npos);

    // Again: a hit, preprocessed but not compiled.
    CHECK(cache.object(flags, (s.root / "src" / "probe.cpp").string(), scratch, cc.run()) == first);
    CHECK(cc.compiled == 1);
    CHECK(cc.preprocessed == 2);

    // A copy in another folder (its line markers name another path): the same object.
    fs::copy_file(s.root / "src" / "probe.cpp", s.root / "other" / "probe.cpp");
    fs::copy_file(s.root / "src" / "lab.h", s.root / "other" / "lab.h");
    CHECK(cache.object(flags, (s.root / "other" / "probe.cpp").string(), scratch, cc.run()) ==
          first);
    CHECK(cc.compiled == 1);

    // Other flags, or a changed header: compiled anew.
    const std::string optimised = cache.object(
        {"/bin/true", "-O3"}, (s.root / "src" / "probe.cpp").string(), scratch, cc.run());
    CHECK(optimised != first);
    CHECK(cc.compiled == 2);
    write(s.root / "src" / "lab.h", "int f(int);\n");
    const std::string changed =
        cache.object(flags, (s.root / "src" / "probe.cpp").string(), scratch, cc.run());
    CHECK(changed != first);
    CHECK(changed != optimised);
    CHECK(cc.compiled == 3);
    // No preprocessed text is left in the caller's scratch folder.
    CHECK(fs::is_empty(scratch));
}

TEST_CASE("object cache: a failed compile is not cached", "[object_cache]") {
    Scratch s;
    write(s.root / "src" / "bad.cpp", "int broken(\n");
    const ObjectCache cache((s.root / "cache").string());
    int calls = 0;
    auto failing = [&](const std::vector<std::string>& argv, const std::string& output) {
        ++calls;
        if (std::find(argv.begin(), argv.end(), "-E") != argv.end()) {
            write(output, readAll(s.root / "src" / "bad.cpp"));
            return true;
        }
        return false;
    };
    CHECK(cache
              .object({"/bin/true"}, (s.root / "src" / "bad.cpp").string(),
                      (s.root / "scratch").string(), failing)
              .empty());
    CHECK(cache
              .object({"/bin/true"}, (s.root / "src" / "bad.cpp").string(),
                      (s.root / "scratch").string(), failing)
              .empty());
    CHECK(calls == 4); // both times preprocessed and compiled
    for (const auto& entry : fs::directory_iterator(s.root / "cache"))
        FAIL("left in the cache: " << entry.path());
}

TEST_CASE("object cache: off in a folder that is not the grader's alone", "[object_cache]") {
    Scratch s;
    CHECK_FALSE(ObjectCache("").enabled());
    fs::create_directories(s.root / "shared");
    chmod((s.root / "shared").c_str(), 0770);
    CHECK_FALSE(ObjectCache((s.root / "shared").string()).enabled());
    chmod((s.root / "shared").c_str(), 0700);
    CHECK(ObjectCache((s.root / "shared").string()).enabled());
    fs::create_directory_symlink(s.root / "shared", s.root / "link");
    CHECK_FALSE(ObjectCache((s.root / "link").string()).enabled());
    CHECK_FALSE(ObjectCache((s.root / "no" / "such" / "parent").string()).enabled());

    // Off: nothing is compiled through it, so the caller compiles itself.
    FakeCompiler cc;
    write(s.root / "src" / "a.cpp", "int a;\n");
    CHECK(ObjectCache("")
              .object({"/bin/true"}, (s.root / "src" / "a.cpp").string(),
                      (s.root / "scratch").string(), cc.run())
              .empty());
    CHECK(cc.preprocessed + cc.compiled == 0);
}

TEST_CASE("object cache: a linked program is keyed by its objects, libraries and flags",
          "[object_cache]") {
    Scratch s;
    const ObjectCache cache((s.root / "cache").string());
    write(s.root / "src" / "a.o", "object a");
    write(s.root / "src" / "lib.a", "library");
    write(s.root / "src" / "probe", "program");
    const std::vector<std::string> objects{(s.root / "src" / "a.o").string()},
        libraries{(s.root / "src" / "lib.a").string()}, flags{"/bin/true", "-O2"};
    const std::string key = cache.programKey(objects, libraries, flags);
    CHECK_FALSE(cache.fetchProgram(key, (s.root / "out").string()));
    cache.storeProgram(key, (s.root / "src" / "probe").string());
    REQUIRE(cache.fetchProgram(key, (s.root / "out").string()));
    CHECK(readAll(s.root / "out") == "program");
    CHECK(access((s.root / "out").c_str(), X_OK) == 0);

    CHECK(cache.programKey(objects, libraries, {"/bin/true", "-O3"}) != key);
    write(s.root / "src" / "a.o", "object a, changed");
    CHECK(cache.programKey(objects, libraries, flags) != key);
    write(s.root / "src" / "a.o", "object a");
    CHECK(cache.programKey(objects, libraries, flags) == key);
    write(s.root / "src" / "lib.a", "library, rebuilt");
    CHECK(cache.programKey(objects, libraries, flags) != key);
}
