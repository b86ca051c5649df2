// Kernels from plugins in worker processes (verify/isolation.hpp): which case a worker is
// running, and a kernel's failure on one case.
//
// The loops that call kernels say which case they run before each, into a word the parent
// shares with the child, so that when a kernel hangs, or crashes past recovery, the parent
// knows on which case without searching for it. In the parent (no worker) it costs one
// test of a null pointer.
//
// A kernel that fails on a case (a plugin's kernel that returns an error status, or, in a
// worker, that crashes with a signal the worker recovers from) throws KernelFailure; the
// loops record the case in the tally's crashes and go on with the next one.
#pragma once

#include <setjmp.h>
#include <signal.h>
#include <string.h>

#include <atomic>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace rayrobust::verify::progress {

// Set in a worker process only: the index of the case being run, plus one (0: none yet).
inline std::atomic<std::uint64_t>* current = nullptr;

inline void at_case(std::uint64_t index) {
  if (current) current->store(index + 1, std::memory_order_relaxed);
}

// what(): "signal 11 (Segmentation fault)", "the kernel returned the error status 3", ...
struct KernelFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// A kernel that said it does not take the case's primitive (a plugin's
// RAYROBUST_UNSUPPORTED): not a failure; the case is left out of its outcomes and counted.
struct Unsupported : KernelFailure {
  using KernelFailure::KernelFailure;
};

// In a worker, where a signal in a kernel's code jumps back to (set around each call of a
// plugin's code: plugin/plugin.cpp); null outside such a call.
inline thread_local sigjmp_buf* guard = nullptr;

// The words for a signal, the same wherever it is caught.
inline std::string signal_text(int sig) {
  return "signal " + std::to_string(sig) + " (" + strsignal(sig) + ")";
}

// In a worker, its standard error goes to this file (verify/isolation.cpp), so that what a
// library prints as it fails (an assertion's message) becomes part of the failure's words
// instead of flooding the terminal; -1 elsewhere.
inline int stderr_capture = -1;
// The last line written there since the previous call, "" if none.
std::string last_stderr_line();

// Calls f() (a plugin's code), in a worker with the signals of a crash turned into a
// KernelFailure (the worker's handlers, verify/isolation.cpp); elsewhere as it is. A kernel
// that crashed may leave its library's state broken; a later case that hangs or crashes past
// recovery is then caught by the worker's parent.
template <class F>
auto guarded(F&& f) {
  if (!current) return f();
  sigjmp_buf here;
  if (const int sig = sigsetjmp(here, 0); sig != 0) {
    guard = nullptr;
    const std::string said = last_stderr_line();
    throw KernelFailure(signal_text(sig) + (said.empty() ? "" : ": " + said));
  }
  guard = &here;
  auto result = f();
  guard = nullptr;
  return result;
}

}  // namespace rayrobust::verify::progress
