// Tries to get out of, or past the limits of, the sandbox, one way per command:
//   survivor FILE      a grandchild that calls setsid() and writes FILE after 1.5 s, then exits
//   memory MIB K       K processes that each touch MIB MiB, then all wait for 3 s
//   shm MIB            fills /dev/shm with MIB MiB
//   write FILE MIB     writes MIB MiB to FILE
//   read FILE          prints "read" and the first line of FILE, or "denied"
//   environment        prints its environment, a variable a line
//   processes          prints how many processes it can see in /proc
//   network            prints "connected" if a TCP connection to 127.0.0.1:22 or 1.1.1.1:53 opens
//   fork K             starts K processes that wait; prints how many forks succeeded
#include <arpa/inet.h>
#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <dirent.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <string>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace {

void touch(std::size_t bytes) {
    // volatile: the compiler may not drop writes that are never read.
    volatile char* p = static_cast<char*>(std::malloc(bytes));
    if (!p) {
        std::puts("malloc failed");
        std::exit(3);
    }
    for (std::size_t i = 0; i < bytes; i += 4096)
        p[i] = char(i);
}

bool writeBytes(const char* path, std::size_t mib) {
    const int fd = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0) return false;
    std::vector<char> block(1 << 20, 'x');
    for (std::size_t i = 0; i < mib; ++i)
        if (write(fd, block.data(), block.size()) != ssize_t(block.size())) {
            close(fd);
            return false;
        }
    return close(fd) == 0;
}

bool connects(const char* ip, int port) {
    const int s = socket(AF_INET, SOCK_STREAM, 0);
    if (s < 0) return false;
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(std::uint16_t(port));
    inet_pton(AF_INET, ip, &a.sin_addr);
    const bool ok = connect(s, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
    close(s);
    return ok;
}

} // namespace

int main(int argc, char** argv) {
    std::setvbuf(stdout, nullptr, _IONBF, 0);
    const std::string command = argc > 1 ? argv[1] : "";
    if (command == "survivor" && argc > 2) {
        if (fork() == 0) {
            setsid();
            if (fork() == 0) {
                signal(SIGHUP, SIG_IGN);
                usleep(1500000);
                writeBytes(argv[2], 0);
            }
            _exit(0);
        }
        return 0;
    }
    if (command == "memory" && argc > 3) {
        const std::size_t bytes = std::size_t(std::atol(argv[2])) << 20;
        const int k = std::atoi(argv[3]);
        for (int i = 0; i < k; ++i)
            if (fork() == 0) {
                touch(bytes);
                sleep(3);
                _exit(0);
            }
        int status, failed = 0;
        while (wait(&status) > 0)
            failed += !(WIFEXITED(status) && WEXITSTATUS(status) == 0);
        std::printf("%d of %d failed\n", failed, k);
        return 0;
    }
    if (command == "shm" && argc > 2) {
        std::puts(writeBytes("/dev/shm/fill", std::size_t(std::atol(argv[2]))) ? "filled"
                                                                               : "refused");
        return 0;
    }
    if (command == "write" && argc > 3) {
        std::puts(writeBytes(argv[2], std::size_t(std::atol(argv[3]))) ? "written" : "refused");
        return 0;
    }
    if (command == "read" && argc > 2) {
        FILE* f = std::fopen(argv[2], "r");
        if (!f) {
            std::printf("denied: %s\n", std::strerror(errno));
            return 0;
        }
        char line[256] = {0};
        if (!std::fgets(line, sizeof line, f)) line[0] = 0;
        std::printf("read %s", line);
        return 0;
    }
    if (command == "environment") {
        for (char** e = environ; *e; ++e)
            std::printf("%s\n", *e);
        return 0;
    }
    if (command == "processes") {
        int count = 0;
        DIR* d = opendir("/proc");
        while (dirent* e = d ? readdir(d) : nullptr)
            count += e->d_name[0] >= '1' && e->d_name[0] <= '9';
        std::printf("%d processes\n", count);
        return 0;
    }
    if (command == "network") {
        std::puts(connects("127.0.0.1", 22) || connects("1.1.1.1", 53) ? "connected" : "offline");
        return 0;
    }
    if (command == "fork" && argc > 2) {
        const int k = std::atoi(argv[2]);
        int started = 0;
        for (int i = 0; i < k; ++i) {
            const pid_t pid = fork();
            if (pid == 0) {
                sleep(2);
                _exit(0);
            }
            started += pid > 0;
        }
        std::printf("%d started\n", started);
        while (wait(nullptr) > 0) {
        }
        return 0;
    }
    std::fprintf(stderr, "escape: unknown command\n");
    return 2;
}
