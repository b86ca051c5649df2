#include "rayrobust/verify/isolation.hpp"

#include <poll.h>
#include <setjmp.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <functional>
#include <map>
#include <new>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "rayrobust/verify/case_io.hpp"
#include "rayrobust/verify/checkpoint.hpp"
#include "rayrobust/verify/progress.hpp"

namespace rayrobust::verify {
namespace {

// How much processor time a child may take: 1 s and 2 ms per case and kernel (the oracle
// counted as one). A unit of 1000 cases, oracle and kernels, takes well under a second in the
// default build (the slowest oracles, the cylinder's and the Bezier patch's on grazing rays,
// some tenths); a hanging kernel costs three limits (the run that hangs, the run of the cases
// before it, the case alone).
double time_limit(std::uint64_t cases, std::size_t kernels) {
  return 1.0 + 0.002 * double(cases) * double(kernels + 1);
}

// A worker's handler of the signals a crashing kernel raises: back to the kernel's call
// (progress::guard), which throws KernelFailure, or, outside a kernel, the signal's
// default action. SA_NODEFER leaves the signal unblocked after the jump; the alternate stack
// lets a kernel's stack overflow be caught too.
extern "C" void on_kernel_signal(int sig) {
  if (progress::guard) siglongjmp(*progress::guard, sig);
  signal(sig, SIG_DFL);
  raise(sig);
}
}  // namespace

std::string progress::last_stderr_line() {
  static off_t read_to = 0;
  if (stderr_capture < 0) return "";
  const off_t end = lseek(stderr_capture, 0, SEEK_END);
  if (end <= read_to) return "";
  std::string text(std::size_t(end - read_to), '\0');
  const ssize_t n = pread(stderr_capture, text.data(), text.size(), read_to);
  read_to = end;
  if (n <= 0) return "";
  text.resize(std::size_t(n));
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  std::string line = text.substr(text.find_last_of('\n') + 1);
  // A long message (an assertion's, which names the function) keeps its start and its end
  // (the failed condition).
  if (line.size() > 240) line = line.substr(0, 80) + " ... " + line.substr(line.size() - 150);
  return line;
}

namespace {

void recover_from_signals() {
  static char stack[1 << 16];
  stack_t ss{};
  ss.ss_sp = stack;
  ss.ss_size = sizeof stack;
  sigaltstack(&ss, nullptr);
  struct sigaction sa {};
  sa.sa_handler = on_kernel_signal;
  sa.sa_flags = SA_NODEFER | SA_ONSTACK;
  sigemptyset(&sa.sa_mask);
  for (const int sig : {SIGSEGV, SIGBUS, SIGILL, SIGFPE, SIGABRT}) sigaction(sig, &sa, nullptr);
}

// A unit's result, or why its child failed.
struct Attempt {
  std::optional<UnitResult> result;
  std::string failure;
  bool hang = false;                       // stopped at its time limit
  std::optional<std::uint64_t> last_case;  // where it failed, if it got to a case
};

Attempt attempt(const Family& family, std::uint64_t seed, const std::string& scalar,
                const std::string& cls, std::uint64_t begin, std::uint64_t end,
                const std::vector<std::string>& names, const std::vector<policy::Kind>& kinds,
                std::uint64_t policy_cases, double scale = 1.0) {
  auto child = run_in_child(
      [&] {
        return unit_json(family.run_unit(seed, scalar, cls, begin, end, names, kinds, policy_cases))
            .dump();
      },
      scale * time_limit(end - begin, names.size()));
  Attempt a;
  a.failure = std::move(child.failure);
  a.hang = child.hang;
  a.last_case = child.last_case;
  if (child.output) {
    try {
      a.result = unit_from(nlohmann::json::parse(*child.output));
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

// What one kernel contributes to a unit: its tallies (the plain one and its policy points,
// in run_unit's order) and their kernel seconds.
struct KernelPart {
  std::vector<Tally> tallies;
  std::vector<double> seconds;
};

// One plugin kernel alone over [begin, end): its tallies, the failing cases bisected out
// (they go into the first tally's crashes).
KernelPart isolated_part(const Family& family, std::uint64_t seed, const std::string& scalar,
                         const std::string& cls, std::uint64_t begin, std::uint64_t end,
                         const std::string& name, const std::vector<policy::Kind>& kinds,
                         std::uint64_t policy_cases) {
  std::vector<kernels::VariantInfo> storage;
  const auto* info = info_of(family, name, storage);
  std::optional<KernelPart> total;
  const auto absorb = [&](const UnitResult& r) {
    if (!total) {
      total = KernelPart{r.tallies, r.kernel_seconds};
      return;
    }
    if (r.tallies.size() != total->tallies.size() ||
        r.kernel_seconds.size() != total->seconds.size())
      throw std::logic_error("kernel " + name + ": units of different tally layouts");
    for (std::size_t i = 0; i < r.tallies.size(); ++i) total->tallies[i].merge(r.tallies[i]);
    for (std::size_t i = 0; i < r.kernel_seconds.size(); ++i)
      total->seconds[i] += r.kernel_seconds[i];
  };
  std::map<std::uint64_t, nlohmann::json> crashes;
  // The failing case is the one the child last said it ran (verify/progress.hpp); the cases
  // before it run again without it. Where the child names none in [lo, end) (it failed
  // before its first case), or the cases before it fail again, the case is found by
  // bisection instead.
  //
  // A case is a hang only by its own time: a unit stopped at its limit may be many slow cases,
  // none past the limit alone, so the case is run alone, within the limit of one case, and is
  // recorded only if it fails there too (with that run's failure, which names its limit, so the
  // record depends on the case and not on the unit it was found in). A crash is recorded as
  // found (it crashes alone too). A kernel stopped on a case that is no hang alone is slow: the
  // unit's rest runs again with four times the time (which changes the path to the cases, never
  // what is recorded of them), up to 4^5 times; past that, a kernel that hangs only after
  // other cases (state it keeps between calls) has its case recorded with the unit's failure.
  double scale = 1.0;
  constexpr double max_scale = 1024.0;
  // Whether `failed` stands for case `index` alone (its failure then in the case's own
  // words); if not, the case's result alone is absorbed into `alone`.
  const auto confirmed = [&](std::uint64_t index, Attempt& failed,
                             std::optional<UnitResult>& alone) {
    if (!failed.hang) return true;
    auto a = attempt(family, seed, scalar, cls, index, index + 1, {name}, kinds, policy_cases);
    if (a.result) {
      alone = std::move(a.result);
      return false;
    }
    failed.failure = std::move(a.failure);
    return true;
  };
  const auto record = [&](std::uint64_t index, const std::string& failure) {
    crashes[index] = crash_json(family.name(), {seed, cls, index}, scalar, info->plugin, failure);
  };
  for (std::uint64_t lo = begin; lo < end;) {
    auto whole = attempt(family, seed, scalar, cls, lo, end, {name}, kinds, policy_cases, scale);
    if (whole.result) {
      absorb(*whole.result);
      break;
    }
    if (whole.last_case && *whole.last_case >= lo && *whole.last_case < end) {
      const std::uint64_t at = *whole.last_case;
      std::optional<UnitResult> alone;
      if (!confirmed(at, whole, alone) && scale < max_scale) {
        scale *= 4.0;  // slow, not a hang: again, with more time
        continue;
      }
      if (at == lo) {
        if (alone)
          absorb(*alone);
        else
          record(at, whole.failure);
        lo = at + 1;
        continue;
      }
      auto before = attempt(family, seed, scalar, cls, lo, at, {name}, kinds, policy_cases, scale);
      if (before.result) {
        absorb(*before.result);
        if (alone)
          absorb(*alone);
        else
          record(at, whole.failure);
        lo = at + 1;
        continue;
      }
    }
    // [lo, good) succeeds, [lo, bad) fails: the case bad - 1 fails.
    std::uint64_t good = lo, bad = end;
    std::optional<UnitResult> good_result;
    Attempt failed = std::move(whole);
    while (bad - good > 1) {
      const std::uint64_t mid = good + (bad - good) / 2;
      auto a = attempt(family, seed, scalar, cls, lo, mid, {name}, kinds, policy_cases, scale);
      if (a.result) {
        good = mid;
        good_result = std::move(a.result);
      } else {
        bad = mid;
        failed = std::move(a);
      }
    }
    if (good_result) absorb(*good_result);
    std::optional<UnitResult> alone;
    if (confirmed(bad - 1, failed, alone))
      record(bad - 1, failed.failure);
    else
      absorb(*alone);
    lo = bad;
  }
  if (!total) {
    // Every case failed, or the kernel ran on none: its empty tallies (an empty unit calls
    // no kernel).
    absorb(family.run_unit(seed, scalar, cls, begin, begin, {name}, kinds, policy_cases));
  }
  if (total->tallies.empty()) {
    if (!crashes.empty())
      throw std::logic_error("kernel " + name + " crashed in a unit in which it has no tally");
    return *total;
  }
  for (auto& [i, c] : crashes) total->tallies[0].crash(i, std::move(c));
  return *total;
}

}  // namespace

ChildOutcome run_in_child(const std::function<std::string()>& work, double seconds) {
  // The word in which the child says which case it runs (verify/progress.hpp).
  void* shared = mmap(nullptr, sizeof(std::atomic<std::uint64_t>), PROT_READ | PROT_WRITE,
                      MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (shared == MAP_FAILED) throw std::runtime_error(std::string("mmap: ") + std::strerror(errno));
  auto* word = new (shared) std::atomic<std::uint64_t>(0);
  struct Unmap {
    void* p;
    ~Unmap() { munmap(p, sizeof(std::atomic<std::uint64_t>)); }
  } unmap{shared};
  int fd[2];
  if (pipe(fd) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    progress::current = word;
    recover_from_signals();
    // Standard error into a file of its own (progress::stderr_capture).
    if (const int capture = memfd_create("rayrobust-worker-stderr", 0); capture >= 0) {
      dup2(capture, STDERR_FILENO);
      progress::stderr_capture = capture;
    }
    close(fd[0]);
    int code = 0;
    try {
      const std::string s = work();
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
  // The limit is the child's processor time (its CPU clock, all its threads), so that a
  // loaded machine, where a child gets a fraction of a core, records no hang that an idle one
  // does not: a case is a hang by the work it takes, whatever else runs. A child that waits
  // without working (a deadlock, a sleep) is stopped by the wall clock, at 20 times the limit
  // and at least 60 s.
  clockid_t cpu_clock{};
  const bool has_cpu_clock = clock_getcpuclockid(pid, &cpu_clock) == 0;
  const auto cpu_seconds = [&]() -> double {
    timespec ts{};
    if (!has_cpu_clock || clock_gettime(cpu_clock, &ts) != 0) return 0.0;
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
  };
  const double wall_seconds = std::max(60.0, 20.0 * seconds);
  const auto wall_deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(wall_seconds);
  enum class Stop { none, work, wait } stop = Stop::none;
  std::string data;
  char buffer[1 << 16];
  for (;;) {
    if (cpu_seconds() > seconds) {
      stop = Stop::work;
      break;
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                          wall_deadline - std::chrono::steady_clock::now())
                          .count();
    if (left <= 0) {
      stop = Stop::wait;
      break;
    }
    pollfd p{fd[0], POLLIN, 0};
    const int ready = poll(&p, 1, int(std::min<long long>(left, 100)));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) continue;
    const ssize_t n = read(fd[0], buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    data.append(buffer, std::size_t(n));
  }
  close(fd[0]);
  if (stop != Stop::none) kill(pid, SIGKILL);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  ChildOutcome out;
  if (const std::uint64_t at = word->load(); at > 0) out.last_case = at - 1;
  if (stop != Stop::none) {
    char limit[96];
    if (stop == Stop::work)
      std::snprintf(limit, sizeof limit, "%.1f s of processor time", seconds);
    else
      std::snprintf(limit, sizeof limit, "%.1f s, waiting", wall_seconds);
    out.hang = true;
    out.failure = std::string("no answer within ") + limit + " (a hang)";
  } else if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    out.failure = progress::signal_text(sig);
  } else if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    // (A kernel's error status is a failure of its case, recorded in the child: exit 3 is
    // another exception.)
    out.failure = WEXITSTATUS(status) == 3 ? "an exception in the worker"
                                           : "exit status " + std::to_string(WEXITSTATUS(status));
  } else {
    out.output = std::move(data);
  }
  return out;
}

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
  // Something failed: the built-in kernels here, each plugin kernel alone, and the tallies
  // put where the whole unit has them: an empty unit (which calls no kernel) gives that
  // layout, and each kernel's tallies come in the same order from its own run.
  std::vector<std::string> builtin, isolated;  // in the order of `names`
  const auto variants = family.variants();
  for (const auto& name : names) {
    const bool from_plugin = std::any_of(variants.begin(), variants.end(), [&](const auto& v) {
      return v.name == name && !v.plugin.empty();
    });
    (from_plugin ? isolated : builtin).push_back(name);
  }
  const UnitResult layout =
      family.run_unit(seed, scalar, cls, begin, begin, names, kinds, policy_cases);
  UnitResult base = family.run_unit(seed, scalar, cls, begin, end, builtin, kinds, policy_cases);
  if (base.kernel_seconds.size() != base.tallies.size())
    throw std::logic_error("a unit's kernel seconds are not one per tally");
  std::map<std::string, KernelPart> parts;
  for (std::size_t i = 0; i < base.tallies.size(); ++i) {
    auto& part = parts[base.tallies[i].kernel];
    part.tallies.push_back(std::move(base.tallies[i]));
    part.seconds.push_back(base.kernel_seconds[i]);
  }
  for (const auto& name : isolated)
    parts[name] = isolated_part(family, seed, scalar, cls, begin, end, name, kinds, policy_cases);
  UnitResult out;
  out.oracle = base.oracle;
  std::map<std::string, std::size_t> taken;
  for (const auto& slot : layout.tallies) {
    auto& part = parts[slot.kernel];
    std::size_t& k = taken[slot.kernel];
    if (k >= part.tallies.size() || part.tallies[k].policy != slot.policy ||
        part.tallies[k].param != slot.param)
      throw std::logic_error("kernel " + slot.kernel + ": its tallies differ from the unit's");
    out.tallies.push_back(std::move(part.tallies[k]));
    out.kernel_seconds.push_back(k < part.seconds.size() ? part.seconds[k] : 0.0);
    ++k;
  }
  return out;
}

}  // namespace rayrobust::verify
