// libFuzzer target over the readers of what users hand rayrobust: the bytes as a case
// file (every family's, through replay) and as a results file (report and recommend).
// It aborts on a crash, on an exception other than the readers' own refusals
// (CaseFormatError, ResultsFormatError, nlohmann::json::exception), and on a silent
// rounding: a case that is accepted must echo every coordinate it was given exactly, as
// MPFR (independent of the reader's strtod) reads both texts, and its echo must replay as
// the same case.
#include <mpfr.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <sstream>
#include <string>

#include "fuzz/fuzz_dictionary.hpp"
#include "nlohmann/json.hpp"
#include "rayrobust/report/recommend.hpp"
#include "rayrobust/report/report_md.hpp"
#include "rayrobust/verify/case_io.hpp"
#include "rayrobust/verify/family.hpp"

namespace {

using nlohmann::json;
namespace verify = rayrobust::verify;
namespace report = rayrobust::report;

[[noreturn]] void fail(const std::string& what, const std::string& detail) {
  std::fprintf(stderr, "readers_fuzz: %s: %s\n", what.c_str(), detail.c_str());
  std::abort();
}

// The text's value rounded to `bits` bits (exponent unbounded) and whether that was
// exact; false if MPFR does not read all of it as a number.
bool mpfr_read(mpfr_t x, const std::string& text, int& ternary) {
  char* end = nullptr;
  ternary = mpfr_strtofr(x, text.c_str(), &end, 0, MPFR_RNDN);
  return end == text.c_str() + text.size() && !text.empty();
}

// Every coordinate the input gave, against the one the echo says was run.
void check_exact(const json& given, const json& echoed, int bits, const std::string& path) {
  if (given.is_object() && echoed.is_object()) {
    for (auto it = given.begin(); it != given.end(); ++it)
      if (echoed.contains(it.key()))
        check_exact(it.value(), echoed[it.key()], bits, path + "." + it.key());
    return;
  }
  if (given.is_array() && echoed.is_array()) {
    for (std::size_t i = 0; i < given.size() && i < echoed.size(); ++i)
      check_exact(given[i], echoed[i], bits, path + "[" + std::to_string(i) + "]");
    return;
  }
  if (!echoed.is_string()) return;
  const std::string out = echoed.get<std::string>();
  if (out.find("0x") == std::string::npos && out.find("inf") == std::string::npos &&
      out.find("nan") == std::string::npos)
    return;  // not a coordinate
  const std::string in = given.is_string() ? given.get<std::string>() : given.dump();
  mpfr_t a, b;
  mpfr_inits2(bits, a, b, static_cast<mpfr_ptr>(nullptr));
  int ta = 0, tb = 0;
  const bool read_a = mpfr_read(a, in, ta), read_b = mpfr_read(b, out, tb);
  const bool same = read_a && read_b && ta == 0 && tb == 0 &&
                    ((mpfr_nan_p(a) && mpfr_nan_p(b)) ||
                     (!mpfr_nan_p(a) && !mpfr_nan_p(b) && mpfr_equal_p(a, b) &&
                      mpfr_signbit(a) == mpfr_signbit(b)));
  mpfr_clears(a, b, static_cast<mpfr_ptr>(nullptr));
  if (read_a && !same)
    fail("an accepted number was not read exactly", path + ": " + in + " ran as " + out);
}

// Runs f: true if it returned, false on one of the readers' own refusals; any other
// exception propagates (a finding).
template <class F>
bool accepted(F&& f) {
  try {
    f();
    return true;
  } catch (const verify::CaseFormatError&) {
  } catch (const report::ResultsFormatError&) {
  } catch (const json::exception&) {
  }
  return false;
}

void fuzz_case(const std::string& text) {
  json j;
  if (!accepted([&] { j = verify::parse_case_json(text); })) return;
  if (!j.is_object() || !j.contains("family") || !j["family"].is_string()) return;
  const auto* family = verify::find_family(j["family"].get<std::string>());
  if (!family) return;
  std::ostringstream out;
  if (!accepted([&] { family->replay(j, out); })) return;
  const std::string echo_line = out.str().substr(0, out.str().find('\n'));
  const json echo = verify::parse_case_json(echo_line);
  check_exact(j, echo, j.value("scalar", std::string()) == "float" ? 24 : 53, "case");
  std::ostringstream again;
  family->replay(echo, again);  // its own echo must be read, and be the same case
  if (again.str().substr(0, again.str().find('\n')) != echo_line)
    fail("a case's echo replays as another case", echo_line);
}

void fuzz_results(const std::string& text) {
  json r;
  if (!accepted([&] { r = json::parse(text); })) return;
  accepted([&] { (void)report::build_report(r); });
  accepted([&] { (void)report::recommend(r, {}); });
}

// Every key of a JSON document, into `keys`.
void collect_keys(const json& j, std::set<std::string>& keys) {
  if (j.is_object())
    for (auto it = j.begin(); it != j.end(); ++it) {
      keys.insert(it.key());
      collect_keys(it.value(), keys);
    }
  if (j.is_array())
    for (const auto& e : j) collect_keys(e, keys);
}

}  // namespace

// The readers' input is text: the dictionary holds the scalars' magic values as a case file
// writes them (hexadecimal, as JSON strings), and every family's names, classes and case
// keys (from a generated case file of each class), so a new family's come with it.
rayrobust::fuzz::Description rayrobust::fuzz::describe() {
  constexpr std::size_t max_len = 8192;  // room for a small results file (the seeds' are 5.6 kB)
  std::string dict = "# The readers' tokens (fuzz/readers_fuzz.cpp).\n";
  const auto quoted = [](const std::string& s) { return "\"" + s + "\""; };
  const auto add = [&](const char* scalar, const auto& values) {
    for (const auto& m : values)
      dict +=
          dictionary_entry(std::string(scalar) + "_" + m.name, quoted(verify::hex(m.value)), true);
  };
  add("float", magic_values<float>());
  add("double", magic_values<double>());
  std::set<std::string> words = {"float", "double"}, keys;
  for (const auto* family : verify::families()) {
    words.insert(std::string(family->name()));
    for (const auto cls : family->classes()) {
      words.insert(std::string(cls));
      if (cls != "secondary")
        collect_keys(family->case_json(1, std::string(cls), 0, "double"), keys);
    }
  }
  for (const auto& w : words) dict += dictionary_entry("word_" + w, quoted(w), true);
  for (const auto& k : keys) dict += dictionary_entry("key_" + k, quoted(k) + ":", true);
  for (const char* literal : {"true", "false", "null"})
    dict += dictionary_entry(literal, literal, true);
  return {max_len, dict};
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuzz_case(text);
  fuzz_results(text);
  return 0;
}
