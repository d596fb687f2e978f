// The data channel between a probe program (child) and the autograder (parent).
//
// A probe is a small program we write: a probe main linked with the student's code. It runs in a
// child process (see child_process.h) and hands its results to the parent over file descriptor 3,
// so the student's own printing on stdout/stderr can never be mistaken for a result.
//
// Wire format (every integer little-endian, whatever the host):
//   header : 4 bytes magic "MCGR", u32 version (= kChannelVersion), u32 nonce length, nonce
//            bytes (the run's nonce: the parent hands it to the probe as the argument
//            --channel-nonce=N)
//   record : u8 type, u32 name length, name bytes, u64 count, payload
//            type 'V' values : payload = count doubles, each the raw 8 bytes of its IEEE-754 bits
//                              (NaN payloads, -0 and infinities survive exactly)
//            type 'T' text   : payload = count bytes (any bytes, not necessarily UTF-8)
//            type 'X' error  : name = kind ("not_implemented", "exception", "bad_alloc"),
//                              payload = count bytes of message
//            type 'E' end    : name length 0, count = the number of records before it; written
//                              by finish(), must be last
// A stream without the end marker is incomplete: the probe did not return normally (it crashed,
// was killed, or student code called exit()). The nonce and the count bind the records to one
// run of the harness: results copied from another run, or written beside the harness's own, do
// not parse. They prove nothing about the values themselves (student code shares the probe's
// process and could write the same bytes): the grader checks those by replaying
// (docs/autograder.md).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mc::grade {

inline constexpr std::uint32_t kChannelVersion = 2;
/// The descriptor the channel lives on in the child.
inline constexpr int kChannelFd = 3;
/// Names (and error kinds) longer than this are a format error: a real probe never needs them.
inline constexpr std::size_t kMaxChannelNameBytes = 1024;
/// Longest nonce; the parent's are 32 hex digits.
inline constexpr std::size_t kMaxChannelNonceBytes = 64;
/// The probe's first argument when the parent gives it a nonce: this, then the nonce.
inline constexpr const char* kChannelNonceArgument = "--channel-nonce=";

// ---------------------------------------------------------------------------------------------
// Child side: for probe programs only, never for student code.

class ChannelWriter {
public:
    /// Writes the header, with `nonce` (at most kMaxChannelNonceBytes), on `fd` (the channel
    /// fd 3 when run by the autograder). If `fd` is not open (a probe started by hand from a
    /// shell), says so once on stderr and discards results.
    explicit ChannelWriter(int fd = kChannelFd, std::string_view nonce = {});
    ChannelWriter(const ChannelWriter&) = delete;
    ChannelWriter& operator=(const ChannelWriter&) = delete;

    /// Each name may be used once per channel (values and texts share one namespace); the parent
    /// treats a repeated name as a format error. Each record is written at once, unbuffered, so
    /// results handed over before a crash still reach the parent.
    void put(std::string_view name, const std::vector<double>& values);
    void put(std::string_view name, double value);
    void putText(std::string_view name, std::string_view text);
    /// Reports why the probe has no result. kind: "not_implemented" (message = the function's
    /// name), "exception" (message = what()), "bad_alloc". Allocates no memory, so it works
    /// right after a std::bad_alloc.
    void error(std::string_view kind, std::string_view message);
    /// The end marker: the probe's body returned normally. Nothing may be written after it.
    void finish();

    /// False once a write failed or if the fd was never open.
    bool ok() const { return ok_; }

private:
    void writeRecord(char type, std::string_view name, std::uint64_t count, const void* payload,
                     std::size_t payloadBytes);
    void writeAll(const void* data, std::size_t bytes);

    int fd_;
    bool ok_ = true;
    std::uint64_t records_ = 0;
};

/// A probe's arguments: argv[0] as `program`, the rest in `args`.
struct ProbeArgs {
    std::string program;
    std::vector<std::string> args;
};

/// Exit status of runProbe when the body failed and the failure was reported on the channel.
inline constexpr int kProbeFailedExitCode = 1;

/// Runs a probe's body with a ChannelWriter on fd 3 and turns every way it can fail into an
/// error record: mc::NotImplemented → "not_implemented" (message: the function's name),
/// std::bad_alloc → "bad_alloc", any other std::exception → "exception" (message: what()),
/// anything else thrown → "exception". A first argument --channel-nonce=N gives the header's
/// nonce and is left out of ProbeArgs. On success writes the end marker and returns 0;
/// on failure returns kProbeFailedExitCode. Makes stdout line-buffered first, so that the lines
/// student code printed before a crash reach the report. Use as `return runProbe(argc, argv,
/// body);` in main.
int runProbe(int argc, char** argv,
             const std::function<void(const ProbeArgs&, ChannelWriter&)>& body);

// ---------------------------------------------------------------------------------------------
// Parent side.

struct ChannelError {
    std::string kind;    ///< "not_implemented", "exception", "bad_alloc" (or whatever was sent)
    std::string message; ///< the function's name for "not_implemented", what() for "exception"
};

struct ChannelData {
    /// True only if the stream is well formed and ends with the end marker.
    bool complete = false;
    std::map<std::string, std::vector<double>> values;
    std::map<std::string, std::string> texts;
    std::optional<ChannelError> error;
    /// Empty if the bytes were well formed (an empty or cut-off-between-records stream is well
    /// formed, only incomplete). Otherwise says what was wrong and at which byte offset; records
    /// read before the bad spot are kept in values/texts/error.
    std::string formatError;
};

/// Parses channel bytes defensively: any input at all gives a ChannelData, never a crash, an
/// allocation larger than the input, or a loop. Counts are checked against the bytes present.
/// A header whose nonce is not `nonce` is a format error, and so is an end marker whose count
/// is not the number of records before it.
ChannelData parseChannel(const std::string& bytes, std::string_view nonce = {});

} // namespace mc::grade
