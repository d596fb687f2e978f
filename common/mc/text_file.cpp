#include "mc/text_file.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace mc {

bool writeTextFileAtomically(const std::string& path, const std::string& contents,
                             std::string* error) {
    auto fail = [&](const std::string& tmp) {
        if (error) *error = path + ": cannot write: " + std::strerror(errno);
        if (!tmp.empty()) unlink(tmp.c_str());
        return false;
    };
    // A new file with a name nobody could have guessed (mkstemp opens it with O_EXCL), so a link
    // planted where the temporary file will be cannot redirect the write; the rename then
    // replaces `path` itself, a link there included, never the file a link points to.
    std::string tmp = path + ".XXXXXX";
    const int fd = mkstemp(tmp.data());
    if (fd < 0) return fail("");
    std::size_t done = 0;
    while (done < contents.size()) {
        const ssize_t n = write(fd, contents.data() + done, contents.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            close(fd);
            return fail(tmp);
        }
        done += std::size_t(n);
    }
    // Readable by everyone only once whole, like a file the program had written itself.
    const mode_t mask = umask(0);
    umask(mask);
    if (fchmod(fd, 0666 & ~mask) != 0 || close(fd) != 0) return fail(tmp);
    if (std::rename(tmp.c_str(), path.c_str()) != 0) return fail(tmp);
    return true;
}

} // namespace mc
