// A scratch folder for one test case, removed afterwards.
#pragma once

#include <filesystem>
#include <string>
#include <unistd.h>

namespace mc::grade::test {

struct TempDir {
    std::filesystem::path path;
    explicit TempDir(const std::string& tag) {
        static int counter = 0;
        path = std::filesystem::temp_directory_path() /
               ("mcgrade-image-" + tag + "-" + std::to_string(getpid()) + "-" +
                std::to_string(counter++));
        std::filesystem::remove_all(path);
        std::filesystem::create_directories(path);
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path, ec);
    }
    std::string str() const { return path.string(); }
};

} // namespace mc::grade::test
