// The grader's job runner: every job runs once, the caller sees them finish in order, jobs run
// side by side, and one marked to run alone never shares the time with another.
#include "core/job_runner.h"
#include "mclab_catch.h"

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

using mc::grade::JobRunner;

namespace {

struct Watch {
    std::atomic<int> running{0}, mostAtOnce{0};
    std::vector<int> runs, runningWhenAloneRan;
    explicit Watch(std::size_t n) : runs(n, 0), runningWhenAloneRan(n, -1) {}
    void run(std::size_t i, bool alone) {
        const int now = ++running;
        for (int seen = mostAtOnce; now > seen && !mostAtOnce.compare_exchange_weak(seen, now);) {
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        if (alone) runningWhenAloneRan[i] = running;
        ++runs[i];
        --running;
    }
};

} // namespace

TEST_CASE("job runner: every job once, side by side, seen in order", "[job_runner]") {
    const std::size_t n = 12;
    Watch watch(n);
    std::vector<std::size_t> finishedWhenSeen;
    {
        JobRunner jobs(
            n, 3, [](std::size_t) { return false; }, [&](std::size_t i) { watch.run(i, false); });
        for (std::size_t i = 0; i < n; ++i) {
            jobs.waitFor(i);
            CHECK(watch.runs[i] == 1); // finished, and its effects visible here
        }
    }
    for (int r : watch.runs)
        CHECK(r == 1);
    CHECK(watch.mostAtOnce >= 2);
    CHECK(watch.mostAtOnce <= 3);
}

TEST_CASE("job runner: a job marked alone runs with no other", "[job_runner]") {
    const std::size_t n = 15;
    Watch watch(n);
    auto alone = [](std::size_t i) { return i % 5 == 2; };
    {
        JobRunner jobs(n, 4, alone, [&](std::size_t i) { watch.run(i, alone(i)); });
        jobs.waitFor(n - 1);
    }
    for (std::size_t i = 0; i < n; ++i) {
        CHECK(watch.runs[i] == 1);
        if (alone(i)) CHECK(watch.runningWhenAloneRan[i] == 1);
    }
    CHECK(watch.mostAtOnce >= 2); // the others still ran side by side
}

TEST_CASE("job runner: one worker, no jobs, more workers than jobs", "[job_runner]") {
    Watch one(4);
    {
        JobRunner jobs(
            4, 1, [](std::size_t) { return false; }, [&](std::size_t i) { one.run(i, false); });
    }
    CHECK(one.mostAtOnce == 1);
    for (int r : one.runs)
        CHECK(r == 1);
    {
        JobRunner none(
            0, 4, [](std::size_t) { return true; }, [](std::size_t) { FAIL("ran"); });
    }
    Watch two(2);
    {
        JobRunner jobs(
            2, 16, [](std::size_t) { return false; }, [&](std::size_t i) { two.run(i, false); });
    }
    CHECK(two.runs == std::vector<int>{1, 1});
}
