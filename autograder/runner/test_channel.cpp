// The data channel: writer and parser agree, and the parser survives any bytes at all.
#include "channel.h"
#include "mclab_catch.h"

#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <sys/mman.h>
#include <unistd.h>

using namespace mc::grade;

namespace {

// Runs `write` on a ChannelWriter over an in-memory file and returns the bytes it wrote.
template <typename Write>
std::string written(Write&& write) {
    int fd = memfd_create("channel-test", MFD_CLOEXEC);
    REQUIRE(fd >= 0);
    {
        ChannelWriter channel(fd);
        write(channel);
        REQUIRE(channel.ok());
    }
    off_t size = lseek(fd, 0, SEEK_END);
    std::string bytes(static_cast<std::size_t>(size), '\0');
    REQUIRE(pread(fd, bytes.data(), bytes.size(), 0) == size);
    close(fd);
    return bytes;
}

double fromBits(std::uint64_t bits) {
    double d;
    std::memcpy(&d, &bits, 8);
    return d;
}

std::uint64_t bitsOf(double d) {
    std::uint64_t bits;
    std::memcpy(&bits, &d, 8);
    return bits;
}

std::string validStream() {
    return written([](ChannelWriter& c) {
        c.put("a", 1.5);
        c.put("b", {1.0, -2.0, 3.0});
        c.putText("t", "hello");
        c.finish();
    });
}

} // namespace

TEST_CASE("channel: values, texts and errors round-trip bit for bit", "[runner][channel]") {
    const std::vector<double> special = {
        -0.0,
        std::numeric_limits<double>::infinity(),
        -std::numeric_limits<double>::infinity(),
        fromBits(0x7ff8000000000123ull), // a quiet NaN with a payload
        fromBits(0xfff0000000000001ull), // a signalling NaN, negative
        std::numeric_limits<double>::denorm_min(),
        std::numeric_limits<double>::max(),
        1e-300};
    const std::string binaryText("a\0b\xff\n", 5);
    ChannelData data = parseChannel(written([&](ChannelWriter& c) {
        c.put("special", special);
        c.put("one", 0.1);
        c.put("none", std::vector<double>{});
        c.putText("text", binaryText);
        c.putText("empty_text", "");
        c.error("exception", "message");
        c.finish();
    }));
    CHECK(data.formatError.empty());
    CHECK(data.complete);
    REQUIRE(data.values.at("special").size() == special.size());
    for (std::size_t i = 0; i < special.size(); ++i)
        CHECK(bitsOf(data.values.at("special")[i]) == bitsOf(special[i]));
    CHECK(data.values.at("one") == std::vector<double>{0.1});
    CHECK(data.values.at("none").empty());
    CHECK(data.texts.at("text") == binaryText);
    CHECK(data.texts.at("empty_text").empty());
    REQUIRE(data.error);
    CHECK(data.error->kind == "exception");
    CHECK(data.error->message == "message");
}

TEST_CASE("channel: many values, across the writer's chunks", "[runner][channel]") {
    std::vector<double> many(1500);
    for (std::size_t i = 0; i < many.size(); ++i)
        many[i] = static_cast<double>(i) * 0.5;
    ChannelData data = parseChannel(written([&](ChannelWriter& c) {
        c.put("many", many);
        c.finish();
    }));
    CHECK(data.complete);
    CHECK(data.values.at("many") == many);
}

TEST_CASE("channel: empty or unfinished streams are incomplete, not malformed",
          "[runner][channel]") {
    ChannelData empty = parseChannel("");
    CHECK_FALSE(empty.complete);
    CHECK(empty.formatError.empty());

    ChannelData unfinished = parseChannel(written([](ChannelWriter& c) { c.put("x", 2.0); }));
    CHECK_FALSE(unfinished.complete);
    CHECK(unfinished.formatError.empty());
    CHECK(unfinished.values.at("x") == std::vector<double>{2.0});
}

TEST_CASE("channel: a stream cut at any byte never parses as complete", "[runner][channel]") {
    const std::string full = validStream();
    REQUIRE(parseChannel(full).complete);
    for (std::size_t cut = 0; cut < full.size(); ++cut) {
        ChannelData data = parseChannel(full.substr(0, cut));
        INFO("cut at " << cut);
        CHECK_FALSE(data.complete);
    }
}

TEST_CASE("channel: malformed streams give a format error", "[runner][channel]") {
    const std::string header("MCGR\2\0\0\0\0\0\0\0", 12);
    auto record = [](char type, const std::string& name, std::uint64_t count) {
        std::string r(1, type);
        for (int i = 0; i < 4; ++i)
            r += static_cast<char>(name.size() >> (8 * i));
        r += name;
        for (int i = 0; i < 8; ++i)
            r += static_cast<char>(count >> (8 * i));
        return r;
    };
    const std::string end = record('E', "", 0);

    struct Case {
        const char* what;
        std::string bytes;
        const char* expected;
    };
    const Case cases[] = {
        {"bad magic", std::string("MCGX\2\0\0\0\0\0\0\0", 12) + end, "bad magic"},
        {"other version", std::string("MCGR\1\0\0\0\0\0\0\0", 12) + end, "version 1"},
        {"absurd nonce length", std::string("MCGR\2\0\0\0\xff\0\0\0", 12), "nonce length"},
        {"nonce cut off", std::string("MCGR\2\0\0\0\5\0\0\0ab", 14), "nonce is cut off"},
        {"end marker counting too few", header + record('T', "x", 0) + end, "counts 0 records"},
        {"header cut off", "MCG", "header is cut off"},
        {"unknown type", header + record('Q', "x", 0) + end, "unknown record type"},
        {"absurd name length", header + std::string("V\xff\xff\xff\xff", 5), "absurd"},
        {"huge count", header + record('V', "x", std::uint64_t{1} << 60) + std::string(64, 'z'),
         "claims"},
        {"count past the end", header + record('T', "x", 10) + "abc", "claims 10 bytes"},
        {"count that overflows × 8", header + record('V', "x", ~std::uint64_t{0}), "claims"},
        {"name used twice", header + record('T', "x", 0) + record('T', "x", 0) + end, "twice"},
        {"value and text share a name", header + record('T', "x", 0) + record('V', "x", 0),
         "twice"},
        {"nameless record", header + record('V', "", 0) + end, "without a name"},
        {"two errors", header + record('X', "exception", 0) + record('X', "bad_alloc", 0),
         "second error"},
        {"malformed end", header + record('E', "x", 0), "end marker"},
        {"bytes after the end", header + end + "junk", "after the end marker"},
    };
    for (const Case& c : cases) {
        INFO(c.what);
        ChannelData data = parseChannel(c.bytes);
        CHECK_FALSE(data.complete);
        CHECK_THAT(data.formatError, Catch::Contains(c.expected));
    }
}

TEST_CASE("channel: random and mutated bytes never crash the parser", "[runner][channel]") {
    std::mt19937_64 rng(12345);
    const std::string valid = validStream();
    for (int trial = 0; trial < 20000; ++trial) {
        std::string bytes = valid;
        if (trial % 2 == 0) {
            // Flip a few bytes of a valid stream, so that deep parts of the parser are reached.
            int flips = 1 + static_cast<int>(rng() % 4);
            for (int f = 0; f < flips; ++f)
                bytes[rng() % bytes.size()] = static_cast<char>(rng());
        } else {
            bytes.resize(rng() % 200);
            for (char& b : bytes)
                b = static_cast<char>(rng());
            if (trial % 4 == 1)
                bytes.replace(0, std::min<std::size_t>(12, bytes.size()), "MCGR\2\0\0\0\0\0\0\0",
                              12);
        }
        ChannelData data = parseChannel(bytes);
        // Whatever was parsed fits in the input: nothing was invented or over-allocated.
        std::size_t stored = 0;
        for (const auto& [name, values] : data.values)
            stored += name.size() + 8 * values.size();
        for (const auto& [name, text] : data.texts)
            stored += name.size() + text.size();
        CHECK(stored <= bytes.size());
        if (data.complete) CHECK(data.formatError.empty());
    }
}

TEST_CASE("channel: a writer on a descriptor that is not open discards quietly",
          "[runner][channel]") {
    ChannelWriter channel(987654);
    CHECK_FALSE(channel.ok());
    channel.put("x", 1.0);
    channel.finish();
    CHECK_FALSE(channel.ok());
}

TEST_CASE("channel: records bound to another run's nonce do not parse", "[runner][channel]") {
    int fd = memfd_create("channel-test", MFD_CLOEXEC);
    REQUIRE(fd >= 0);
    {
        ChannelWriter channel(fd, "3f2a");
        channel.put("x", 1.0);
        channel.finish();
    }
    std::string bytes(static_cast<std::size_t>(lseek(fd, 0, SEEK_END)), '\0');
    REQUIRE(pread(fd, bytes.data(), bytes.size(), 0) == ssize_t(bytes.size()));
    close(fd);
    CHECK(parseChannel(bytes, "3f2a").complete);
    const ChannelData other = parseChannel(bytes, "9c01");
    CHECK_FALSE(other.complete);
    CHECK_THAT(other.formatError, Catch::Contains("nonce of another run"));
    CHECK_FALSE(parseChannel(bytes).complete); // no nonce expected, one given
}
