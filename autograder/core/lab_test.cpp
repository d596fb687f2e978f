#include "lab_test.h"

#include "mc/image.h"
#include "mc/rng.h"
#include "mc/text_file.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>
#include <random>
#include <thread>

namespace mc::grade {

TestContext::TestContext(const LabSpec& lab, const TestSpec& test, std::string probe,
                         std::uint64_t seed, double perCheckAlpha,
                         std::function<std::string()> referenceProbe)
    : lab_(lab), test_(test), probe_(std::move(probe)), seed_(seed), alpha_(perCheckAlpha),
      referenceProbe_(std::move(referenceProbe)) {}

CheckCount fixedChecks(int k) {
    return [k](const TestSpec&) { return k; };
}

CheckCount checksPerEntry(const char* arrayParam) {
    std::string key = arrayParam;
    return [key](const TestSpec& t) {
        auto it = t.params.find(key);
        return it != t.params.end() && it->is_array() ? int(it->size()) : 0;
    };
}

const ChannelData& TestContext::run(const std::vector<std::string>& args) {
    return runWith(probe_, args);
}

const ChannelData& TestContext::runWith(const std::string& probe,
                                        const std::vector<std::string>& args) {
    std::vector<std::string> argv{probe};
    argv.insert(argv.end(), args.begin(), args.end());
    ChildLimits limits;
    limits.wallSeconds = lab_.seconds;
    limits.memoryBytes = std::size_t(lab_.memoryMiB * 1024.0 * 1024.0);
    limits.runAs = probeUser_;
    // Without a sandbox (ChildLimits::userProcesses): a timed probe alone, others with a few
    // threads of their own (a render's worker), never enough to fill the process table.
    limits.userProcesses = timed_ ? 1 : 16;
    limits.channelNonce = freshNonce();
    if (sandbox_) {
        limits.sandbox = sandbox_;
        limits.sandbox->readOnly.push_back(probe);
    }
    last_ = runChild(argv, limits);
    seconds_ += last_.seconds;
    if (!last_.output.empty())
        addOutput(last_.output +
                  (last_.outputTruncated
                       ? "\n[... " + std::to_string(last_.outputBytes) + " bytes in all]\n"
                       : std::string()));
    using O = ChildResult::Outcome;
    switch (last_.outcome) {
    case O::Completed:
        return last_.data;
    case O::NotImplemented:
        throw ProbeFailure(Status::NotImplemented,
                           "not implemented: " +
                               (last_.data.error ? last_.data.error->message : std::string("?")));
    case O::TimedOut:
        // Printing in a hot loop is the usual reason a correct estimator runs out of time.
        if (last_.outputBytes > (std::size_t(1) << 20))
            throw ProbeFailure(
                Status::Error,
                "your code did not finish within " + num(lab_.seconds) + " s while printing " +
                    num(double(last_.outputBytes) / (1 << 20)) +
                    " MiB of output: printing inside the loop is slow; remove the debug output");
        throw ProbeFailure(Status::Error, "your code " + last_.explanation());
    default:
        throw ProbeFailure(Status::Error, "your code " + last_.explanation());
    }
}

void TestContext::addOutput(const std::string& text) {
    if (output_.size() < 8192) output_ += text.substr(0, 8192 - output_.size());
}

void TestContext::forEachCase(std::size_t count,
                              const std::function<void(TestContext&, std::size_t)>& work,
                              const std::function<void(std::size_t)>& judge) {
    std::vector<std::optional<TestContext>> items(count);
    std::vector<std::exception_ptr> failures(count);
    std::atomic<std::size_t> next{0}, firstFailure{count};
    auto worker = [&] {
        for (std::size_t i; (i = next++) < count && i < firstFailure.load();) {
            items[i].emplace(*this);
            items[i]->last_ = {};
            items[i]->output_.clear();
            items[i]->seconds_ = 0.0;
            try {
                work(*items[i], i);
            } catch (...) {
                failures[i] = std::current_exception();
                for (std::size_t f = firstFailure.load();
                     i < f && !firstFailure.compare_exchange_weak(f, i);) {
                }
            }
        }
    };
    std::vector<std::thread> threads;
    for (unsigned t = 1; t < std::min<std::size_t>(parallelRuns_, count); ++t)
        threads.emplace_back(worker);
    worker();
    for (std::thread& t : threads)
        t.join();
    for (std::size_t i = 0; i < count && items[i]; ++i) {
        seconds_ += items[i]->seconds_;
        addOutput(items[i]->output_);
        if (failures[i]) std::rethrow_exception(failures[i]);
        judge(i);
    }
}

const std::vector<double>& TestContext::values(const std::string& name, std::size_t count) const {
    auto it = last_.data.values.find(name);
    if (it == last_.data.values.end())
        throw ProbeFailure(Status::Error,
                           "the probe handed over no '" + name + "' values (garbage output)");
    if (count && it->second.size() != count)
        throw ProbeFailure(Status::Error, "expected " + std::to_string(count) + " '" + name +
                                              "' values, got " + std::to_string(it->second.size()));
    return it->second;
}

std::vector<std::size_t> replayPicks(std::size_t items, std::size_t k) {
    std::vector<std::size_t> all(items);
    for (std::size_t i = 0; i < items; ++i)
        all[i] = i;
    if (items <= k) return all;
    std::random_device device;
    std::mt19937_64 g((std::uint64_t(device()) << 32) ^ device());
    for (std::size_t i = 0; i < k; ++i) // a partial Fisher-Yates shuffle: k distinct indices
        std::swap(all[i], all[i + std::uniform_int_distribution<std::size_t>(0, items - 1 - i)(g)]);
    all.resize(k);
    std::sort(all.begin(), all.end());
    return all;
}

void TestContext::replayInFreshChild(const std::vector<std::string>& args,
                                     const std::vector<ReplayArray>& arrays, std::size_t items,
                                     std::size_t picks) {
    const std::vector<std::size_t> chosen = replayPicks(items, picks);
    if (chosen.empty()) return;
    std::vector<std::string> replayArgs = args;
    std::string list = "pick=";
    for (std::size_t i = 0; i < chosen.size(); ++i)
        list += (i ? "," : "") + std::to_string(chosen[i]);
    replayArgs.push_back(list);
    // Moving the result keeps its map's nodes, so references into the first run's values stay
    // valid while the replay runs, and after it is moved back.
    ChildResult first = std::move(last_);
    struct Restore {
        ChildResult& last;
        ChildResult& first;
        ~Restore() { last = std::move(first); }
    } restore{last_, first};
    runWith(probe_, replayArgs);
    for (const ReplayArray& a : arrays) {
        const auto was = first.data.values.find(a.name);
        if (was == first.data.values.end() || was->second.size() != items * a.perItem)
            throw std::logic_error("replayInFreshChild: the first run has no " +
                                   std::to_string(items * a.perItem) + " '" + a.name + "' values");
        const std::vector<double>& again = values(a.name, chosen.size() * a.perItem);
        for (std::size_t k = 0; k < chosen.size(); ++k)
            for (std::size_t j = 0; j < a.perItem; ++j) {
                const double before = was->second[chosen[k] * a.perItem + j];
                const double now = again[k * a.perItem + j];
                if (std::memcmp(&before, &now, sizeof before) == 0) continue;
                throw ProbeFailure(
                    Status::Failed,
                    "the answers are not a function of their inputs: asked again in a fresh "
                    "process for " +
                        std::to_string(chosen.size()) + " of the same " + std::to_string(items) +
                        " inputs, item " + std::to_string(chosen[k]) + " of '" + a.name + "' was " +
                        exactText(before) + " and is now " + exactText(now) +
                        " (an answer must depend on its inputs and the generator it is given "
                        "alone: no random source of its own, no state kept between calls)");
            }
    }
}

void TestContext::attachSvg(TestResult& result, const std::string& name, const std::string& title,
                            const std::string& svg) {
    if (attachmentsDir_.empty()) return;
    std::error_code ec;
    std::filesystem::create_directories(attachmentsDir_, ec);
    const std::string file = lab_.lab + "_" + test_.id + "_" + name;
    std::string error;
    if (mc::writeTextFileAtomically(attachmentsDir_ + "/" + file, svg, &error))
        result.attachments.push_back({title, attachmentsPrefix_ + file});
}

bool TestContext::attachImage(TestResult& result, const std::string& name, const std::string& title,
                              const mc::Image& image, double exposure) {
    if (attachmentsDir_.empty()) return false;
    std::error_code ec;
    std::filesystem::create_directories(attachmentsDir_, ec);
    const std::string file = lab_.lab + "_" + test_.id + "_" + name + ".png";
    std::string error;
    if (!mc::writePng(attachmentsDir_ + "/" + file, image, exposure, &error)) return false;
    result.attachments.push_back({title, attachmentsPrefix_ + file});
    return true;
}

std::string exactText(double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

std::uint64_t testSeed(std::uint64_t runSeed, const std::string& lab, const std::string& testId) {
    std::uint64_t h = 1469598103934665603ULL; // FNV-1a over the names
    for (char c : lab + "/" + testId)
        h = (h ^ std::uint8_t(c)) * 1099511628211ULL;
    return mixBits(runSeed ^ mixBits(h));
}

std::string num(double v) {
    return num(v, 4);
}

std::string num(double v, int digits) {
    if (std::isnan(v)) return "NaN";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    digits = std::clamp(digits, 1, 17);
    char buf[48];
    const double a = std::fabs(v);
    if (v == 0.0 || (a >= 1e-3 && a < 1e5))
        std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    else
        std::snprintf(buf, sizeof buf, "%.*e", digits - 1, v);
    return buf;
}

std::string numTo(double v, double resolution) {
    if (!std::isfinite(v) || v == 0.0) return num(v);
    if (!(resolution > 0.0) || !std::isfinite(resolution)) return num(v, 17);
    // One digit below the resolution: a value 1.4 resolutions off its bound then shows as 1.4
    // of them, not as 1.
    const int digits =
        int(std::floor(std::log10(std::fabs(v)))) - int(std::floor(std::log10(resolution))) + 2;
    return num(v, std::clamp(digits, 4, 17));
}

std::pair<std::string, std::string> numPair(double a, double b) {
    for (int digits = 4;; ++digits) {
        std::string x = num(a, digits), y = num(b, digits);
        if (x != y || digits == 17 || a == b || !std::isfinite(a) || !std::isfinite(b))
            return {x, y};
    }
}

std::string withinText(double value, double target, double tolerance) {
    // Digits enough to resolve a tenth of the tolerance, and more while the printed value, read
    // back, lies on the other side of the bound than the value itself (1.01 tolerances off).
    const bool outside = !(std::fabs(value - target) <= tolerance);
    auto readsOutside = [&](const std::string& text) {
        return !(std::fabs(std::stod(text) - target) <= tolerance);
    };
    std::string shown = numTo(value, tolerance);
    if (std::isfinite(value) && std::isfinite(target))
        for (int digits = 5; digits <= 17 && readsOutside(shown) != outside; ++digits)
            if (std::string more = num(value, digits); more.size() > shown.size()) shown = more;
    return shown + " (off by " + num(value - target) + "; needs " + numTo(target, tolerance) +
           " within " + num(tolerance) + ")";
}

std::string atMostText(double value, double bound) {
    const auto [v, b] = numPair(value, bound);
    return v + " (needs <= " + b + ")";
}

std::string atLeastText(double value, double bound) {
    const auto [v, b] = numPair(value, bound);
    return v + " (needs >= " + b + ")";
}

bool showsNonFinite(const std::string& line) {
    std::string word;
    auto isNonFinite = [](const std::string& w) {
        return w == "nan" || w == "inf" || w == "infinity";
    };
    for (char ch : line) {
        const unsigned char c = static_cast<unsigned char>(ch);
        if (std::isalpha(c) && c < 0x80) {
            word += char(std::tolower(c));
            continue;
        }
        if (isNonFinite(word)) return true;
        word.clear();
    }
    return isNonFinite(word);
}

bool reportsRejection(const std::string& line) {
    return line.find("< α") != std::string::npos;
}

bool Verdicts::check(bool pass, const std::string& line, std::vector<std::string>& details,
                     std::initializer_list<double> values) {
    std::string text = line;
    if (pass) {
        bool finite = true;
        for (double v : values)
            finite = finite && std::isfinite(v);
        if (!finite || showsNonFinite(line)) {
            pass = false;
            text += " (fails: a value here is NaN or Inf, and a value that is not finite is "
                    "never right)";
        } else if (reportsRejection(line)) {
            pass = false;
            text += " (fails: p < α, the test rejects)";
        }
    }
    passed = passed && pass;
    details.push_back(std::string(pass ? "ok    " : "FAIL  ") + text);
    return pass;
}

} // namespace mc::grade
