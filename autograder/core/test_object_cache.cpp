// The cache of compiled course files: a hit only for the same flags, source and included headers,
// a miss for any change to them, and no cache at all in a folder others can write.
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

// A stand-in compiler: "-c SOURCE" writes an object holding the source and the header named on
// its first line ("include NAME", looked up in the -I folder), and with "-MF FILE" a dependency
// file naming both, as a compiler's -MD does.
struct FakeCompiler {
    int compiled = 0;
    ObjectCache::Run run() {
        return [this](const std::vector<std::string>& argv, const std::string& output) {
            const auto at = [&](const std::string& flag) {
                for (std::size_t i = 0; i + 1 < argv.size(); ++i)
                    if (argv[i] == flag) return argv[i + 1];
                return std::string();
            };
            std::string includeDir;
            for (const std::string& a : argv)
                if (a.rfind("-I", 0) == 0) includeDir = a.substr(2);
            ++compiled;
            const fs::path source = at("-c");
            const std::string text = readAll(source);
            std::string deps = output + ": " + source.string();
            std::string header;
            if (text.rfind("include ", 0) == 0) {
                const fs::path h = fs::path(includeDir) / text.substr(8, text.find('\n') - 8);
                header = readAll(h);
                deps += " \\\n " + h.string();
            }
            if (!at("-MF").empty()) write(at("-MF"), deps + "\n");
            write(output, "object of " + text + header);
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

TEST_CASE("object cache: the same source and headers compile once", "[object_cache]") {
    Scratch s;
    fs::create_directories(s.root / "include");
    write(s.root / "src" / "probe.cpp", "include lab.h\nint main() {}\n");
    write(s.root / "include" / "lab.h", "int f();\n");
    const ObjectCache cache((s.root / "cache").string());
    REQUIRE(cache.enabled());
    FakeCompiler cc;
    const std::vector<std::string> flags{"/bin/true", "-O2", "-I" + (s.root / "include").string()};
    const std::string scratch = (s.root / "scratch").string();
    const std::string probe = (s.root / "src" / "probe.cpp").string();

    const std::string first = cache.object(flags, probe, scratch, cc.run());
    REQUIRE(!first.empty());
    CHECK(cc.compiled == 1);
    CHECK(readAll(first).find("int main()") != std::string::npos);

    // Again: a hit, without running the compiler.
    CHECK(cache.object(flags, probe, scratch, cc.run()) == first);
    CHECK(cc.compiled == 1);

    // A copy of the source in another folder (the grader's scratch copies): the same object.
    fs::copy_file(probe, s.root / "other" / "probe.cpp");
    CHECK(cache.object(flags, (s.root / "other" / "probe.cpp").string(), scratch, cc.run()) ==
          first);
    CHECK(cc.compiled == 1);

    // Other flags, a changed header, a changed source: compiled anew.
    std::vector<std::string> optimisedFlags = flags;
    optimisedFlags[1] = "-O3";
    const std::string optimised = cache.object(optimisedFlags, probe, scratch, cc.run());
    CHECK(optimised != first);
    CHECK(cc.compiled == 2);
    write(s.root / "include" / "lab.h", "int f(int);\n");
    const std::string changed = cache.object(flags, probe, scratch, cc.run());
    CHECK(changed != first);
    CHECK(changed != optimised);
    CHECK(cc.compiled == 3);
    CHECK(readAll(changed).find("int f(int);") != std::string::npos);
    // Back to the first header: the first object again, still cached.
    write(s.root / "include" / "lab.h", "int f();\n");
    CHECK(cache.object(flags, probe, scratch, cc.run()) == first);
    CHECK(cc.compiled == 4); // the manifest named the other header's content: compiled, same key
    write(s.root / "src" / "probe.cpp", "include lab.h\nint main() { return 1; }\n");
    CHECK(cache.object(flags, probe, scratch, cc.run()) != first);
    CHECK(cc.compiled == 5);
    // A header that is gone is a miss, not an error.
    fs::remove(s.root / "include" / "lab.h");
    CHECK(cache.object(flags, probe, scratch, cc.run()) != "");
    CHECK(cc.compiled == 6);
    // No dependency file is left in the caller's scratch folder.
    CHECK(fs::is_empty(scratch));
}

TEST_CASE("object cache: a failed compile is not cached", "[object_cache]") {
    Scratch s;
    write(s.root / "src" / "bad.cpp", "int broken(\n");
    const ObjectCache cache((s.root / "cache").string());
    int calls = 0;
    auto failing = [&](const std::vector<std::string>&, const std::string&) {
        ++calls;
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
    CHECK(calls == 2); // compiled both times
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
    CHECK(cc.compiled == 0);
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
