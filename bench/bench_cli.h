// What every benchmark's command line and output folder share: --quick (the short run the demo
// makes), --out DIR (where its table, plots and section.json go), -h/--help, and writing a file
// or its demo section into DIR, or stopping with the path and the reason.
#pragma once

#include "mc/demo_section.h"
#include "mc/text_file.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>
#include <system_error>
#include <vector>

namespace mc::bench {

/// A flag of one benchmark's own that takes a value (e.g. --score FILE): `take` receives it.
struct ValueFlag {
    std::string name;
    std::function<void(const std::string&)> take;
};

/// A benchmark's name and usage line, for its messages.
struct BenchProgram {
    std::string name;  ///< e.g. "mclab-bench-path"
    std::string usage; ///< the arguments, e.g. "[--quick] [--out DIR]"

    /// Prints "NAME: message" to stderr and exits with status `status`.
    [[noreturn]] void fail(const std::string& message, int status = 1) const {
        std::fprintf(stderr, "%s: %s\n", name.c_str(), message.c_str());
        if (status == 2) std::fprintf(stderr, "usage: %s %s\n", name.c_str(), usage.c_str());
        std::exit(status);
    }

    /// Reads argv: --quick sets `quick`, --out DIR sets `outDir` (kept when absent), each of
    /// `extra` takes its value. -h or --help prints the usage and exits 0; an unknown flag, or
    /// one without its value, exits 2 naming it. Then makes the folder outDir (exits 1 when it
    /// cannot).
    void parse(int argc, char** argv, bool& quick, std::string& outDir,
               std::vector<ValueFlag> extra = {}) const {
        extra.push_back({"--out", [&outDir](const std::string& v) { outDir = v; }});
        for (int i = 1; i < argc; ++i) {
            const std::string a = argv[i];
            if (a == "--quick") {
                quick = true;
                continue;
            }
            if (a == "-h" || a == "--help") {
                std::printf("usage: %s %s\n", name.c_str(), usage.c_str());
                std::exit(0);
            }
            const ValueFlag* flag = nullptr;
            for (const ValueFlag& f : extra)
                if (a == f.name) flag = &f;
            if (!flag) fail("unknown argument '" + a + "'", 2);
            if (i + 1 >= argc) fail(a + " needs a value", 2);
            flag->take(argv[++i]);
        }
        std::error_code ec;
        std::filesystem::create_directories(outDir, ec);
        if (ec) fail("cannot create --out directory '" + outDir + "': " + ec.message());
    }

    /// Writes dir/file (atomically: never half written) and says so; exits 1 when it cannot.
    void write(const std::string& dir, const std::string& file, const std::string& contents) const {
        const std::string path = dir + "/" + file;
        std::string error;
        if (!mc::writeTextFileAtomically(path, contents, &error)) fail(error);
        std::printf("wrote %s\n", path.c_str());
    }

    /// Writes dir/section.json, the benchmark's part of the demo page; exits 1 when it cannot.
    void writeSection(const std::string& dir, const mc::DemoSection& section) const {
        std::string error;
        if (!mc::writeDemoSection(dir, section, &error)) fail(error);
        std::printf("wrote %s/section.json\n", dir.c_str());
    }
};

} // namespace mc::bench
