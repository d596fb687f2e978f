// Reads all of stdin until EOF and hands it back.
#include "channel.h"

#include <iostream>
#include <iterator>
#include <string>

int main(int argc, char** argv) {
    return mc::grade::runProbe(argc, argv, [](const mc::grade::ProbeArgs&, auto& channel) {
        std::string text((std::istreambuf_iterator<char>(std::cin)),
                         std::istreambuf_iterator<char>());
        channel.putText("stdin", text);
        channel.put("bytes", static_cast<double>(text.size()));
    });
}
