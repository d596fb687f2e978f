#include "mc/text_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>

namespace mc {

bool writeTextFileAtomically(const std::string& path, const std::string& contents,
                             std::string* error) {
    const std::string tmp = path + ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        out << contents;
        out.flush();
        if (!out) {
            if (error) *error = path + ": cannot write: " + std::strerror(errno);
            std::remove(tmp.c_str());
            return false;
        }
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        if (error) *error = path + ": cannot write: " + std::strerror(errno);
        std::remove(tmp.c_str());
        return false;
    }
    return true;
}

} // namespace mc
