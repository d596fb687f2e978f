// The grader compiles a probe with the flags the suite itself was compiled with: every flag it
// passes appears in the build's own compile command of a suite source (compile_commands.json).
#include "mclab_catch.h"
#include "probe_toolchain.h"

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace {

std::vector<std::string> split(const std::string& list, char by) {
    std::vector<std::string> items;
    std::stringstream in(list);
    for (std::string item; std::getline(in, item, by);)
        if (!item.empty()) items.push_back(item);
    return items;
}

} // namespace

TEST_CASE("probe flags: the suite's own compile flags", "[probe_flags]") {
    std::ifstream in(MCLAB_BINARY_DIR "/compile_commands.json");
    REQUIRE(in);
    const nlohmann::json commands = nlohmann::json::parse(in);
    std::string suiteCommand;
    for (const auto& entry : commands)
        if (entry.at("file").get<std::string>().find("/common/mc/image.cpp") != std::string::npos)
            suiteCommand = entry.contains("command") ? entry.at("command").get<std::string>() : "";
    REQUIRE_FALSE(suiteCommand.empty());
    const std::vector<std::string> suiteFlags = split(suiteCommand, ' ');
    const std::vector<std::string> probeFlags = split(mc::grade::toolchain::kCompileFlags, ';');
    REQUIRE_FALSE(probeFlags.empty());
    for (const std::string& flag : probeFlags) {
        INFO("probe flag " << flag << " in: " << suiteCommand);
        CHECK(std::find(suiteFlags.begin(), suiteFlags.end(), flag) != suiteFlags.end());
    }
    // And the optimisation level the suite uses is the probe's too.
    for (const std::string& flag : suiteFlags)
        if (flag.rfind("-O", 0) == 0) {
            INFO("suite flag " << flag);
            CHECK(std::find(probeFlags.begin(), probeFlags.end(), flag) != probeFlags.end());
        }
    CHECK(suiteFlags.front() == mc::grade::toolchain::kCompiler);
}
