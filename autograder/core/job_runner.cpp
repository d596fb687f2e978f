#include "job_runner.h"

#include <algorithm>

namespace mc::grade {

JobRunner::JobRunner(std::size_t count, unsigned workers, std::function<bool(std::size_t)> alone,
                     std::function<void(std::size_t)> run)
    : alone_(std::move(alone)), run_(std::move(run)), done_(count, false) {
    const std::size_t threads =
        std::clamp<std::size_t>(workers, 1, std::max<std::size_t>(count, 1));
    for (std::size_t i = 0; i < threads && count > 0; ++i)
        threads_.emplace_back([this] { work(); });
}

JobRunner::~JobRunner() {
    for (std::thread& t : threads_)
        t.join();
}

void JobRunner::waitFor(std::size_t i) {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return done_.at(i); });
}

void JobRunner::work() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
        // Taken in order: once a job that runs alone is taken, the next waits for it to finish.
        changed_.wait(lock, [&] { return !aloneTaken_; });
        if (next_ == done_.size()) return;
        const std::size_t i = next_++;
        const bool alone = alone_(i);
        if (alone) {
            aloneTaken_ = true;
            changed_.wait(lock, [&] { return running_ == 0; });
        }
        ++running_;
        lock.unlock();
        run_(i);
        lock.lock();
        --running_;
        done_[i] = true;
        if (alone) aloneTaken_ = false;
        changed_.notify_all();
    }
}

} // namespace mc::grade
