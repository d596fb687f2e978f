// Runs a list of independent jobs on a few threads, in order, where some must run alone.
//
// The grader's tests are independent (each has its own seed, probes and files), so several run at
// once; a test that measures the student's CPU time must not share the cores with another.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace mc::grade {

class JobRunner {
public:
    /// Starts jobs 0 .. count-1 on `workers` threads (at least 1, at most `count`), each thread
    /// taking the next job in order. A job for which `alone(i)` holds starts once every running
    /// job has finished, and no job starts while it runs. `run(i)` must not throw; it runs on a
    /// worker thread, and jobs must not share unguarded state.
    JobRunner(std::size_t count, unsigned workers, std::function<bool(std::size_t)> alone,
              std::function<void(std::size_t)> run);
    /// Waits for every job, then joins the threads.
    ~JobRunner();
    JobRunner(const JobRunner&) = delete;
    JobRunner& operator=(const JobRunner&) = delete;

    /// Blocks until job `i` has finished (its effects are then visible to the caller).
    void waitFor(std::size_t i);

private:
    void work();

    std::function<bool(std::size_t)> alone_;
    std::function<void(std::size_t)> run_;
    std::mutex mutex_;
    std::condition_variable changed_;
    std::vector<bool> done_;
    std::size_t next_ = 0;
    int running_ = 0;
    bool aloneTaken_ = false; ///< a job that runs alone has been taken and has not finished
    std::vector<std::thread> threads_;
};

} // namespace mc::grade
