#include "rayrobust/verify/isolation.hpp"

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>

#include "rayrobust/verify/case_io.hpp"
#include "rayrobust/verify/checkpoint.hpp"

namespace rayrobust::verify {
namespace {

// How long a child may take: 1 s and 2 ms per case and kernel (the oracle counted as one).
// A unit of 1000 cases, oracle and kernels, takes well under a second in the default build
// (the slowest oracle, the cylinder's, about 0.1 s); short enough that a hanging kernel's
// case is found by a bisection of about ten steps in some 10 s.
double time_limit(std::uint64_t cases, std::size_t kernels) {
  return 1.0 + 0.002 * double(cases) * double(kernels + 1);
}

// Why a child failed: "signal 11 (Segmentation fault)", "no answer within 12 s", ...
struct Attempt {
  std::optional<UnitResult> result;
  std::string failure;
};

Attempt attempt(const Family& family, std::uint64_t seed, const std::string& scalar,
                const std::string& cls, std::uint64_t begin, std::uint64_t end,
                const std::vector<std::string>& names, const std::vector<policy::Kind>& kinds,
                std::uint64_t policy_cases) {
  int fd[2];
  if (pipe(fd) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    close(fd[0]);
    int code = 0;
    try {
      const std::string s =
          unit_json(family.run_unit(seed, scalar, cls, begin, end, names, kinds, policy_cases))
              .dump();
      for (std::size_t done = 0; done < s.size();) {
        const ssize_t n = write(fd[1], s.data() + done, s.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) _exit(4);
        done += std::size_t(n);
      }
    } catch (...) {
      code = 3;
    }
    _exit(code);
  }
  close(fd[1]);
  std::string data;
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration<double>(time_limit(end - begin, names.size()));
  bool timed_out = false;
  char buffer[1 << 16];
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                          deadline - std::chrono::steady_clock::now())
                          .count();
    if (left <= 0) {
      timed_out = true;
      break;
    }
    pollfd p{fd[0], POLLIN, 0};
    const int ready = poll(&p, 1, int(std::min<long long>(left, 1000)));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) continue;
    const ssize_t n = read(fd[0], buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    data.append(buffer, std::size_t(n));
  }
  close(fd[0]);
  if (timed_out) kill(pid, SIGKILL);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  Attempt a;
  if (timed_out) {
    char limit[32];
    std::snprintf(limit, sizeof limit, "%.1f", time_limit(end - begin, names.size()));
    a.failure = std::string("no answer within ") + limit + " s (a hang)";
  } else if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    a.failure = "signal " + std::to_string(sig) + " (" + strsignal(sig) + ")";
  } else if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    a.failure = WEXITSTATUS(status) == 3 ? "an exception (the kernel reported an error)"
                                         : "exit status " + std::to_string(WEXITSTATUS(status));
  } else {
    try {
      a.result = unit_from(nlohmann::json::parse(data));
    } catch (const std::exception& e) {
      a.failure = std::string("an unreadable answer (") + e.what() + ")";
    }
  }
  return a;
}

const kernels::VariantInfo* info_of(const Family& family, const std::string& name,
                                    std::vector<kernels::VariantInfo>& storage) {
  storage = family.variants();
  for (const auto& v : storage)
    if (v.name == name) return &v;
  return nullptr;
}

// One plugin kernel alone over [begin, end): its tally, the failing cases bisected out.
Tally isolated_tally(const Family& family, std::uint64_t seed, const std::string& scalar,
                     const std::string& cls, std::uint64_t begin, std::uint64_t end,
                     const std::string& name, const std::vector<policy::Kind>& kinds,
                     std::uint64_t policy_cases, std::vector<double>& seconds) {
  std::vector<kernels::VariantInfo> storage;
  const auto* info = info_of(family, name, storage);
  std::optional<Tally> total;
  const auto absorb = [&](const UnitResult& r) {
    if (r.tallies.empty()) return;
    if (!total) {
      total = r.tallies[0];
    } else {
      total->merge(r.tallies[0]);
    }
    if (!r.kernel_seconds.empty()) seconds[0] += r.kernel_seconds[0];
  };
  std::map<std::uint64_t, nlohmann::json> crashes;
  for (std::uint64_t lo = begin; lo < end;) {
    auto whole = attempt(family, seed, scalar, cls, lo, end, {name}, kinds, policy_cases);
    if (whole.result) {
      absorb(*whole.result);
      break;
    }
    // [lo, good) succeeds, [lo, bad) fails: the case bad - 1 fails.
    std::uint64_t good = lo, bad = end;
    std::optional<UnitResult> good_result;
    std::string failure = whole.failure;
    while (bad - good > 1) {
      const std::uint64_t mid = good + (bad - good) / 2;
      auto a = attempt(family, seed, scalar, cls, lo, mid, {name}, kinds, policy_cases);
      if (a.result) {
        good = mid;
        good_result = std::move(a.result);
      } else {
        bad = mid;
        failure = a.failure;
      }
    }
    if (good_result) absorb(*good_result);
    const std::uint64_t index = bad - 1;
    crashes[index] = {
        {"index", index},
        {"failure", failure},
        {"replay", replay_command(family.name(), {seed, cls, index}, scalar, info->plugin)}};
    lo = bad;
  }
  if (!total) {
    // Every case failed, or the kernel ran on none: an empty tally of its name.
    auto r = attempt(family, seed, scalar, cls, begin, begin, {name}, kinds, policy_cases);
    if (!r.result || r.result->tallies.empty())
      throw std::runtime_error("kernel " + name + ": no tally from an empty unit");
    total = r.result->tallies[0];
  }
  for (auto& [i, c] : crashes) total->crashes[i] = c;
  return *total;
}

}  // namespace

bool has_isolated_kernel(const Family& family, const std::vector<std::string>& names) {
  for (const auto& v : family.variants())
    if (!v.plugin.empty() && std::find(names.begin(), names.end(), v.name) != names.end())
      return true;
  return false;
}

UnitResult run_unit_isolated(const Family& family, std::uint64_t seed, const std::string& scalar,
                             const std::string& cls, std::uint64_t begin, std::uint64_t end,
                             const std::vector<std::string>& names,
                             const std::vector<policy::Kind>& kinds, std::uint64_t policy_cases) {
  auto whole = attempt(family, seed, scalar, cls, begin, end, names, kinds, policy_cases);
  if (whole.result) return std::move(*whole.result);
  // Something failed: the built-in kernels here, each plugin kernel alone.
  std::vector<std::string> builtin, isolated;  // in the order of `names`
  const auto variants = family.variants();
  for (const auto& name : names) {
    const bool from_plugin = std::any_of(variants.begin(), variants.end(), [&](const auto& v) {
      return v.name == name && !v.plugin.empty();
    });
    (from_plugin ? isolated : builtin).push_back(name);
  }
  UnitResult base = family.run_unit(seed, scalar, cls, begin, end, builtin, kinds, policy_cases);
  std::map<std::string, Tally> by_name;
  std::map<std::string, double> seconds_by_name;
  for (std::size_t i = 0; i < base.tallies.size(); ++i) {
    by_name.emplace(base.tallies[i].kernel, base.tallies[i]);
    if (i < builtin.size() && i < base.kernel_seconds.size())
      seconds_by_name[builtin[i]] = base.kernel_seconds[i];
  }
  for (const auto& name : isolated) {
    std::vector<double> seconds{0.0};
    by_name.emplace(name, isolated_tally(family, seed, scalar, cls, begin, end, name, kinds,
                                         policy_cases, seconds));
    seconds_by_name[name] = seconds[0];
  }
  // The tallies in the order of the whole unit's: kernels in `names` order, each followed
  // by its policy tallies as run_unit writes them (a plugin kernel has none).
  UnitResult out;
  out.oracle = base.oracle;
  std::vector<Tally> policy_tallies;
  for (const auto& t : base.tallies)
    if (t.policy != "none") policy_tallies.push_back(t);
  for (const auto& name : names) {
    const auto it = std::find_if(base.tallies.begin(), base.tallies.end(), [&](const Tally& t) {
      return t.kernel == name && t.policy == "none";
    });
    if (it != base.tallies.end()) {
      out.tallies.push_back(*it);
    } else {
      out.tallies.push_back(by_name.at(name));
    }
    out.kernel_seconds.push_back(seconds_by_name[name]);
  }
  out.tallies.insert(out.tallies.end(), policy_tallies.begin(), policy_tallies.end());
  out.kernel_seconds.insert(out.kernel_seconds.end(),
                            base.kernel_seconds.begin() + std::ptrdiff_t(builtin.size()),
                            base.kernel_seconds.end());
  return out;
}

}  // namespace rayrobust::verify
