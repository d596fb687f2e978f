// Prints argv[1] MiB to stdout, exactly: a first line, filler lines, a last line. Then a result.
#include "channel.h"

#include <cstdio>
#include <string>

int main(int argc, char** argv) {
    return mc::grade::runProbe(argc, argv, [](const mc::grade::ProbeArgs& args, auto& channel) {
        const std::size_t total = std::stoul(args.args.at(0)) << 20;
        const std::string first = "FIRST LINE\n", last = "LAST LINE\n";
        std::string filler(1023, 'x');
        filler += '\n';
        std::size_t written = std::fwrite(first.data(), 1, first.size(), stdout);
        while (written + filler.size() + last.size() <= total)
            written += std::fwrite(filler.data(), 1, filler.size(), stdout);
        std::string pad(total - written - last.size(), 'y');
        written += std::fwrite(pad.data(), 1, pad.size(), stdout);
        written += std::fwrite(last.data(), 1, last.size(), stdout);
        std::fflush(stdout);
        channel.put("bytes_written", static_cast<double>(written));
    });
}
