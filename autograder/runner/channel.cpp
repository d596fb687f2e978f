#include "channel.h"

#include "mc/not_implemented.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <new>
#include <unistd.h>

namespace mc::grade {
namespace {

constexpr char kMagic[4] = {'M', 'C', 'G', 'R'};
constexpr std::size_t kHeaderBytes = 12;        // magic, version, nonce length; then the nonce
constexpr std::size_t kRecordHeadBytes = 1 + 4; // type, name length; then name, then u64 count

// Byte-wise encoding, so the format is little-endian on any host.
void storeU32(unsigned char* out, std::uint32_t v) {
    for (int i = 0; i < 4; ++i)
        out[i] = static_cast<unsigned char>(v >> (8 * i));
}
void storeU64(unsigned char* out, std::uint64_t v) {
    for (int i = 0; i < 8; ++i)
        out[i] = static_cast<unsigned char>(v >> (8 * i));
}
std::uint32_t loadU32(const unsigned char* in) {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i)
        v |= static_cast<std::uint32_t>(in[i]) << (8 * i);
    return v;
}
std::uint64_t loadU64(const unsigned char* in) {
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i)
        v |= static_cast<std::uint64_t>(in[i]) << (8 * i);
    return v;
}

// A name from a hostile stream, fit to quote in a message: printable ASCII only, kept short.
std::string printable(const std::string& name) {
    std::string out;
    for (char c : name.substr(0, 64))
        out += (c >= 32 && c < 127) ? c : '?';
    return name.size() > 64 ? out + "..." : out;
}

} // namespace

// ---------------------------------------------------------------------------------------------
// ChannelWriter

ChannelWriter::ChannelWriter(int fd, std::string_view nonce) : fd_(fd) {
    if (fcntl(fd_, F_GETFD) == -1) {
        ok_ = false;
        std::fprintf(stderr,
                     "probe: file descriptor %d is not open, so results are discarded; the "
                     "autograder's runner opens it for the data channel\n",
                     fd_);
        return;
    }
    nonce = nonce.substr(0, kMaxChannelNonceBytes);
    unsigned char header[kHeaderBytes];
    std::memcpy(header, kMagic, 4);
    storeU32(header + 4, kChannelVersion);
    storeU32(header + 8, static_cast<std::uint32_t>(nonce.size()));
    writeAll(header, sizeof header);
    writeAll(nonce.data(), nonce.size());
}

void ChannelWriter::writeAll(const void* data, std::size_t bytes) {
    const auto* p = static_cast<const unsigned char*>(data);
    while (ok_ && bytes > 0) {
        ssize_t n = ::write(fd_, p, bytes);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            ok_ = false; // the parent went away or closed the channel: nothing more to say
            return;
        }
        p += n;
        bytes -= static_cast<std::size_t>(n);
    }
}

void ChannelWriter::writeRecord(char type, std::string_view name, std::uint64_t count,
                                const void* payload, std::size_t payloadBytes) {
    if (type != 'E') ++records_;
    unsigned char head[kRecordHeadBytes];
    head[0] = static_cast<unsigned char>(type);
    storeU32(head + 1, static_cast<std::uint32_t>(name.size()));
    writeAll(head, sizeof head);
    writeAll(name.data(), name.size());
    unsigned char countBytes[8];
    storeU64(countBytes, count);
    writeAll(countBytes, sizeof countBytes);
    writeAll(payload, payloadBytes);
}

void ChannelWriter::put(std::string_view name, const std::vector<double>& values) {
    writeRecord('V', name, values.size(), nullptr, 0);
    // Encode in chunks through a stack buffer: portable byte order, no allocation.
    unsigned char chunk[8 * 512];
    std::size_t i = 0;
    while (i < values.size()) {
        std::size_t n = 0;
        for (; n < 512 && i < values.size(); ++n, ++i) {
            std::uint64_t bits;
            std::memcpy(&bits, &values[i], 8);
            storeU64(chunk + 8 * n, bits);
        }
        writeAll(chunk, 8 * n);
    }
}

void ChannelWriter::put(std::string_view name, double value) {
    std::uint64_t bits;
    std::memcpy(&bits, &value, 8);
    unsigned char payload[8];
    storeU64(payload, bits);
    writeRecord('V', name, 1, payload, 8);
}

void ChannelWriter::putText(std::string_view name, std::string_view text) {
    writeRecord('T', name, text.size(), text.data(), text.size());
}

void ChannelWriter::error(std::string_view kind, std::string_view message) {
    writeRecord('X', kind, message.size(), message.data(), message.size());
}

void ChannelWriter::finish() {
    writeRecord('E', {}, records_, nullptr, 0);
}

// ---------------------------------------------------------------------------------------------
// runProbe

int runProbe(int argc, char** argv,
             const std::function<void(const ProbeArgs&, ChannelWriter&)>& body) {
    // stdout into a pipe is fully buffered: a crash would lose the last lines printed, which are
    // the ones that say where it happened. Line buffering keeps them.
    std::setvbuf(stdout, nullptr, _IOLBF, 0);
    // The run's nonce, from the first argument.
    std::string_view nonce;
    const std::string_view prefix = kChannelNonceArgument;
    int first = 1;
    if (argc > 1 && std::string_view(argv[1]).substr(0, prefix.size()) == prefix) {
        nonce = std::string_view(argv[1]).substr(prefix.size());
        first = 2;
    }
    ChannelWriter channel(kChannelFd, nonce);
    try {
        ProbeArgs args;
        if (argc > 0 && argv[0]) args.program = argv[0];
        for (int i = first; i < argc; ++i)
            args.args.emplace_back(argv[i]);
        body(args, channel);
    } catch (const mc::NotImplemented& e) {
        channel.error("not_implemented", e.function());
        return kProbeFailedExitCode;
    } catch (const std::bad_alloc& e) {
        channel.error("bad_alloc", e.what());
        return kProbeFailedExitCode;
    } catch (const std::exception& e) {
        channel.error("exception", e.what());
        return kProbeFailedExitCode;
    } catch (...) {
        channel.error("exception", "an exception not derived from std::exception");
        return kProbeFailedExitCode;
    }
    channel.finish();
    return 0;
}

// ---------------------------------------------------------------------------------------------
// parseChannel

namespace {

class Parser {
public:
    Parser(const std::string& bytes, std::string_view nonce)
        : p_(reinterpret_cast<const unsigned char*>(bytes.data())), size_(bytes.size()),
          nonce_(nonce) {}

    ChannelData run() {
        if (size_ == 0)
            return std::move(data_); // the probe never started writing: incomplete, not garbage
        if (size_ < kHeaderBytes)
            return fail(0, "the header is cut off (" + std::to_string(size_) + " of " +
                               std::to_string(kHeaderBytes) + " bytes)");
        if (std::memcmp(p_, kMagic, 4) != 0)
            return fail(0, "bad magic (not a probe's data channel)");
        std::uint32_t version = loadU32(p_ + 4);
        if (version != kChannelVersion)
            return fail(4, "version " + std::to_string(version) + ", expected " +
                               std::to_string(kChannelVersion));
        const std::uint32_t nonceBytes = loadU32(p_ + 8);
        if (nonceBytes > kMaxChannelNonceBytes)
            return fail(8, "nonce length " + std::to_string(nonceBytes) + " is absurd");
        if (size_ - kHeaderBytes < nonceBytes) return fail(8, "the nonce is cut off");
        if (std::string_view(reinterpret_cast<const char*>(p_ + kHeaderBytes), nonceBytes) !=
            nonce_)
            return fail(kHeaderBytes, "the stream carries the nonce of another run");
        pos_ = kHeaderBytes + nonceBytes;
        std::uint64_t records = 0;
        // Every record consumes at least 13 bytes, so this loop ends.
        while (pos_ < size_) {
            std::size_t start = pos_;
            if (left() < kRecordHeadBytes) return fail(start, "record header cut off");
            char type = static_cast<char>(p_[pos_]);
            std::uint32_t nameBytes = loadU32(p_ + pos_ + 1);
            pos_ += kRecordHeadBytes;
            if (type != 'V' && type != 'T' && type != 'X' && type != 'E')
                return fail(start, "unknown record type " + std::to_string(p_[start]));
            if (nameBytes > kMaxChannelNameBytes)
                return fail(start, "name length " + std::to_string(nameBytes) + " is absurd");
            if (left() < nameBytes) return fail(start, "name cut off");
            std::string name(reinterpret_cast<const char*>(p_ + pos_), nameBytes);
            pos_ += nameBytes;
            if (left() < 8) return fail(start, "count cut off");
            std::uint64_t count = loadU64(p_ + pos_);
            pos_ += 8;

            if (type == 'E') {
                if (nameBytes != 0) return fail(start, "malformed end marker");
                if (count != records)
                    return fail(start, "the end marker counts " + std::to_string(count) +
                                           " records, but " + std::to_string(records) +
                                           " came before it");
                if (pos_ != size_)
                    return fail(pos_, std::to_string(size_ - pos_) + " bytes after the end marker");
                data_.complete = true;
                return std::move(data_);
            }
            // Compare with the bytes present before allocating anything.
            std::uint64_t unit = type == 'V' ? 8 : 1;
            if (count > left() / unit)
                return fail(start, "record '" + printable(name) + "' claims " +
                                       std::to_string(count) +
                                       (type == 'V' ? " values" : " bytes") + " but only " +
                                       std::to_string(left()) + " bytes follow");
            std::size_t payloadBytes = static_cast<std::size_t>(count * unit);
            const unsigned char* payload = p_ + pos_;
            pos_ += payloadBytes;
            ++records;

            if (type == 'X') {
                if (data_.error) return fail(start, "a second error record");
                data_.error = ChannelError{
                    name, std::string(reinterpret_cast<const char*>(payload), payloadBytes)};
                continue;
            }
            if (name.empty()) return fail(start, "a record without a name");
            if (data_.values.count(name) || data_.texts.count(name))
                return fail(start, "name '" + printable(name) + "' used twice");
            if (type == 'T') {
                data_.texts[name].assign(reinterpret_cast<const char*>(payload), payloadBytes);
            } else {
                std::vector<double>& values = data_.values[name];
                values.resize(static_cast<std::size_t>(count));
                for (std::size_t i = 0; i < values.size(); ++i) {
                    std::uint64_t bits = loadU64(payload + 8 * i);
                    std::memcpy(&values[i], &bits, 8);
                }
            }
        }
        return std::move(data_); // ended between records: well formed but incomplete
    }

private:
    std::size_t left() const { return size_ - pos_; }

    ChannelData fail(std::size_t offset, const std::string& what) {
        data_.complete = false;
        data_.formatError = what + " at byte " + std::to_string(offset);
        return std::move(data_);
    }

    const unsigned char* p_;
    std::size_t size_;
    std::string_view nonce_;
    std::size_t pos_ = 0;
    ChannelData data_;
};

} // namespace

ChannelData parseChannel(const std::string& bytes, std::string_view nonce) {
    return Parser(bytes, nonce).run();
}

} // namespace mc::grade
