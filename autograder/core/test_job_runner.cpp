// The grader's job runner: every job runs once, the caller sees them finish in order, jobs run
// side by side, and one marked to run alone never shares the time with another.
#include "core/job_runner.h"
#include "core/lab_test.h"
#include "mclab_catch.h"

#include <atomic>
#include <chrono>
#include <stdexcept>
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

// TestContext::forEachCase: cases run several at once, but what is recorded is what the loop
// `work(i); judge(i);` records: judged in order, up to the first case that threw, which is then
// rethrown; no case starts once an earlier one has thrown.
TEST_CASE("forEachCase judges in order and stops at the first failing case", "[job_runner]") {
    mc::grade::LabSpec lab;
    mc::grade::TestSpec test;
    mc::grade::TestContext ctx(lab, test, "", 1, 0.01, {});
    ctx.setParallelRuns(2);
    std::vector<int> done(20, 0);
    std::vector<std::size_t> judged;
    std::atomic<int> started{0};
    auto work = [&](mc::grade::TestContext&, std::size_t i) {
        ++started;
        if (i == 5) throw std::runtime_error("case 5 failed");
        // The others take a while, so the failure is recorded long before a worker takes its
        // next case.
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        done[i] = 1;
    };
    CHECK_THROWS_WITH(ctx.forEachCase(20, work, [&](std::size_t i) { judged.push_back(i); }),
                      "case 5 failed");
    CHECK(judged == std::vector<std::size_t>{0, 1, 2, 3, 4});
    // Two workers: after case 5 throws, at most the one case already taken by the other runs.
    CHECK(started.load() <= 7);

    judged.clear();
    ctx.forEachCase(
        8, [](mc::grade::TestContext&, std::size_t) {},
        [&](std::size_t i) { judged.push_back(i); });
    CHECK(judged == std::vector<std::size_t>{0, 1, 2, 3, 4, 5, 6, 7});
}
