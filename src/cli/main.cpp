// rayrobust: the command line. Verbs: list, run, report, replay.
// Errors are one line on stderr and exit status 2; files are written whole or not
// at all (to a temporary name, then renamed).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "rayrobust/fma/fma_twins.hpp"
#include "rayrobust/verify/campaign.hpp"
#include "rayrobust/verify/case_io.hpp"
#include "rayrobust/verify/report_md.hpp"
#include "rayrobust/verify/family.hpp"
#include "rayrobust_build_info.hpp"

namespace fs = std::filesystem;
using namespace rayrobust;

namespace {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The default campaign's size: about a minute on 2 cores here.
constexpr std::uint64_t default_cases = verify::default_cases_per_class;

void write_atomically(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path().empty() ? fs::path(".") : path.parent_path());
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("write failed: " + tmp.string());
  }
  fs::rename(tmp, path);
}

nlohmann::json read_json(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UsageError("cannot read " + path.string());
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw UsageError(path.string() + " is not valid JSON: " + e.what());
  }
}

class ProgressBar {
 public:
  explicit ProgressBar(bool enabled) : enabled_(enabled) {}
  void operator()(std::uint64_t done, std::uint64_t total) {
    if (!enabled_) return;
    const int width = 40;
    const int filled = total ? int(width * done / total) : width;
    std::fprintf(stderr, "\r[%.*s%*s] %llu/%llu cases", filled,
                 "########################################", width - filled, "",
                 static_cast<unsigned long long>(done), static_cast<unsigned long long>(total));
    if (done == total) std::fputc('\n', stderr);
    std::fflush(stderr);
  }

 private:
  bool enabled_;
};

int cmd_list() {
  for (const auto* family : verify::families()) {
    std::cout << "family " << family->name() << "\n  kernels (each in float and double):\n";
    for (const auto& v : family->variants())
      if (!v.deliberately_wrong() && v.build.empty()) std::cout << "    " << v.name << "\n";
    if (fma::available()) {
      std::cout << "  FMA build of the same kernels (" << build_info::kernel_fma_fp_flags
                << "; only with --fma or by name):\n";
      for (const auto& v : family->variants())
        if (v.build == fma::build_tag) std::cout << "    " << v.name << "  [FMA build]\n";
    }
    std::cout << "  deliberately wrong variants (only with --include-wrong or by name):\n";
    for (const auto& v : family->variants())
      if (v.deliberately_wrong())
        std::cout << "    " << v.name << "  [" << v.defect << "; must break " << v.breaks << "]\n";
    std::cout << "  classes:\n";
    for (auto c : family->classes()) std::cout << "    " << c << "\n";
  }
  if (!fma::available()) std::cout << "no FMA build variants: " << fma::unavailable_reason() << "\n";
  return 0;
}

struct RunOptions {
  std::string kernels = "*", classes = "*", out = "reports/out";
  std::uint64_t cases = default_cases, seed = verify::default_seed;
  unsigned threads = 0;
  bool include_wrong = false, include_fma = false, quiet = false;
};

int cmd_run(const RunOptions& o) {
  verify::CampaignConfig cfg;
  cfg.seed = o.seed;
  cfg.cases_per_class = o.cases;
  cfg.threads = o.threads;
  try {
    cfg.kernels = verify::select_kernels({o.kernels, o.include_wrong, o.include_fma});
  } catch (const verify::SelectionError& e) {
    throw UsageError(e.what());
  }
  const auto cglobs = verify::split_globs(o.classes);
  std::vector<std::string> known_classes;
  for (const auto* f : verify::families())
    for (auto c : f->classes())
      if (std::find(known_classes.begin(), known_classes.end(), c) == known_classes.end())
        known_classes.emplace_back(c);
  for (const auto& c : known_classes)
    if (verify::matches_any(cglobs, c)) cfg.classes.push_back(c);
  if (cfg.classes.empty()) throw UsageError("no class matches --classes \"" + o.classes + "\" (see rayrobust list)");
  if (o.cases == 0) throw UsageError("--cases must be at least 1");
  ProgressBar bar(!o.quiet && isatty(STDERR_FILENO));
  cfg.progress = [&](std::uint64_t d, std::uint64_t t) { bar(d, t); };
  const auto result = verify::run_campaign(cfg);
  const fs::path path = fs::path(o.out) / "results.json";
  write_atomically(path, verify::results_json(cfg, result).dump(1) + "\n");
  std::uint64_t broken = 0;
  for (const auto& c : result.claims) broken += c.broken ? 1 : 0;
  std::cerr << "rayrobust: " << result.tallies.size() << " tallies, " << broken
            << " broken claims, " << result.wall_seconds << " s; wrote " << path.string() << "\n";
  return 0;
}

int cmd_report(const std::string& dir) {
  const fs::path in = fs::path(dir) / "results.json";
  const auto results = read_json(in);
  std::string md;
  try {
    md = verify::report_markdown(results);
  } catch (const verify::ResultsFormatError& e) {
    throw UsageError(in.string() + ": " + e.what());
  }
  const fs::path out = fs::path(dir) / "report.md";
  write_atomically(out, md);
  std::cout << out.string() << "\n";
  return 0;
}

int cmd_replay(const std::string& file, const std::string& family_name, std::uint64_t seed,
               const std::string& cls, std::int64_t index, const std::string& scalar) {
  nlohmann::json case_file;
  if (!file.empty()) {
    case_file = read_json(file);
    if (case_file.is_object() && case_file.contains("input")) case_file = case_file["input"];  // a worst-case record
  } else {
    if (cls.empty() || index < 0) throw UsageError("replay needs CASE.json, or --class and --index (with --seed)");
    const auto* family = verify::find_family(family_name);
    if (!family) throw UsageError("unknown family \"" + family_name + "\" (see rayrobust list)");
    if (!family->has_class(cls)) throw UsageError("family " + family_name + " has no class \"" + cls + "\" (see rayrobust list)");
    if (scalar != "float" && scalar != "double") throw UsageError("--scalar must be float or double");
    case_file = family->case_json(seed, cls, std::uint64_t(index), scalar);
  }
  const std::string name = case_file.is_object() && case_file.contains("family") && case_file["family"].is_string()
                               ? case_file["family"].get<std::string>()
                               : std::string("triangle");
  const auto* family = verify::find_family(name);
  const std::string where = file.empty() ? std::string("generated case") : file;
  if (!family) throw UsageError(where + ": unknown family \"" + name + "\"");
  std::ostringstream out;  // printed only when the whole case was read
  try {
    family->replay(case_file, out);
  } catch (const verify::CaseFormatError& e) {
    throw UsageError(where + ": " + e.what());
  } catch (const nlohmann::json::exception& e) {
    throw UsageError(where + ": " + e.what());
  }
  std::cout << out.str();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rayrobust: where, how often and how badly float ray intersection kernels are wrong"};
  app.require_subcommand(1);
  app.add_subcommand("list", "kernel variants and case classes");

  // CLI11 2.1 reads "-1" into an unsigned option as 2^64-1 (strtoull wraps): refuse a sign.
  const CLI::Validator not_negative(
      [](std::string& v) { return v.find('-') == std::string::npos ? std::string() : std::string("must not be negative"); },
      "NONNEGATIVE");

  RunOptions run;
  auto* run_cmd = app.add_subcommand("run", "run a campaign and write DIR/results.json");
  run_cmd->add_option("--kernels", run.kernels, "comma-separated globs of kernel names")->capture_default_str();
  run_cmd->add_option("--classes", run.classes, "comma-separated globs of class names")->capture_default_str();
  run_cmd->add_option("--cases", run.cases, "cases per class and scalar")->capture_default_str()->check(not_negative);
  run_cmd->add_option("--seed", run.seed, "campaign seed")->capture_default_str()->check(not_negative);
  run_cmd->add_option("--threads", run.threads, "worker threads (0: all cores)")->capture_default_str();
  run_cmd->add_option("-o,--out", run.out, "output directory")->capture_default_str();
  run_cmd->add_flag("--include-wrong", run.include_wrong, "also run the deliberately wrong variants");
  run_cmd->add_flag("--fma", run.include_fma,
                    "also run the FMA build of the selected kernels (name@fma; needs a CPU with FMA)");
  run_cmd->add_flag("-q,--quiet", run.quiet, "no progress bar");

  std::string report_dir = "reports/out";
  auto* report_cmd = app.add_subcommand("report", "write DIR/report.md from DIR/results.json");
  report_cmd->add_option("dir", report_dir, "results directory")->capture_default_str();

  std::string replay_file, replay_class, replay_scalar = "double", replay_family = "triangle";
  std::uint64_t replay_seed = 1;
  std::int64_t replay_index = -1;
  auto* replay_cmd = app.add_subcommand("replay", "run every kernel on one case beside the exact answer");
  replay_cmd->add_option("case", replay_file, "a case JSON file (or a worst-case record)");
  replay_cmd->add_option("--family", replay_family, "regenerate a campaign case: family")->capture_default_str();
  replay_cmd->add_option("--seed", replay_seed, "regenerate a campaign case: seed")->check(not_negative);
  replay_cmd->add_option("--class", replay_class, "... class");
  replay_cmd->add_option("--index", replay_index, "... index");
  replay_cmd->add_option("--scalar", replay_scalar, "... scalar (float or double)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "rayrobust: error: " << e.what() << "\n";
    return 2;
  }
  try {
    if (app.got_subcommand("list")) return cmd_list();
    if (run_cmd->parsed()) return cmd_run(run);
    if (report_cmd->parsed()) return cmd_report(report_dir);
    if (replay_cmd->parsed())
      return cmd_replay(replay_file, replay_family, replay_seed, replay_class, replay_index, replay_scalar);
  } catch (const UsageError& e) {
    std::cerr << "rayrobust: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "rayrobust: error: " << e.what() << "\n";
    return 2;
  }
  return 2;
}
