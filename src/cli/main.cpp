// rayrobust: the command line. Verbs: list, run, report, replay.
// Errors are one line on stderr and exit status 2; files are written whole or not
// at all, into an output directory that one process writes at a time (cli/output.hpp).
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>

#include "cli/output.hpp"
#include "oracle/mesh_oracle.hpp"
#include "rayrobust/fma/fma_twins.hpp"
#include "rayrobust/plugin/plugin.hpp"
#include "rayrobust/report/mutation.hpp"
#include "rayrobust/report/recommend.hpp"
#include "rayrobust/report/report_md.hpp"
#include "rayrobust/verify/campaign.hpp"
#include "rayrobust/verify/case_io.hpp"
#include "rayrobust/verify/checkpoint.hpp"
#include "rayrobust/verify/family.hpp"
#include "rayrobust/verify/gate.hpp"
#include "rayrobust/verify/parallel.hpp"
#include "rayrobust/verify/shard.hpp"
#include "rayrobust_build_info.hpp"

namespace fs = std::filesystem;
using namespace rayrobust;

namespace {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The default campaign's size: about a minute on 2 cores here.
constexpr std::uint64_t default_cases = verify::default_cases_per_class;

// A file's bytes, or a UsageError that names it: missing, not a regular file, unreadable.
std::string read_text(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw UsageError("cannot read " + path.string() +
                     (fs::exists(path, ec) ? ": not a regular file" : ": no such file"));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UsageError("cannot read " + path.string());
  try {  // libstdc++ throws from inside the stream on a read error (/proc/self/mem: EIO)
    std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    if (in.bad()) throw UsageError("cannot read " + path.string() + ": read error");
    return text;
  } catch (const std::ios_base::failure& e) {
    throw UsageError("cannot read " + path.string() + ": " + e.what());
  }
}

// A JSON file, or a UsageError that names it (nlohmann reports 1e400 as out_of_range, not
// as a parse error). Case files keep their numbers' text (verify::parse_case_json).
nlohmann::json read_json(const fs::path& path, bool case_file = false) {
  const std::string text = read_text(path);
  try {
    return case_file ? verify::parse_case_json(text) : nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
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

// The claim catalogue, by which a plugin's kernel states its claims.
int cmd_list_claims() {
  for (const auto* c : kernels::claims::catalogue) {
    std::cout << c->name << ": " << c->statement;
    if (kernels::claims::needs_derived_bound(*c))
      std::cout << "  [needs the kernel's own derived bound: built-in kernels only]";
    std::cout << "\n";
  }
  return 0;
}

int cmd_list() {
  for (const auto& p : plugin::loaded())
    std::cout << "plugin " << p.name << (p.version.empty() ? "" : " " + p.version) << " (" << p.path
              << "): " << p.kernels.size() << " kernels\n";
  for (const auto* family : verify::families()) {
    std::cout << "family " << family->name() << "\n  kernels (each in float and double):\n";
    for (const auto& v : family->variants())
      if (!v.deliberately_wrong() && v.build.empty())
        std::cout << "    " << v.name
                  << (v.has_float && v.has_double ? ""
                      : v.has_float               ? "  [float only]"
                                                  : "  [double only]")
                  << "\n";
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
  std::cout << "policies (swept over their grids; --policies):\n";
  for (const auto k : policy::all_kinds) {
    std::cout << "  " << policy::name(k);
    if (policy::has_parameter(k)) {
      std::cout << "  [float:";
      for (double v : policy::grid(k, true)) std::cout << " " << policy::param_label({k, v});
      std::cout << "; double:";
      for (double v : policy::grid(k, false)) std::cout << " " << policy::param_label({k, v});
      std::cout << "]";
    }
    if (policy::deliberately_wrong(k))
      std::cout << "  [deliberately wrong; must break no_self_hit]";
    std::cout << "\n";
  }
  std::cout << "mesh level (the selected aabb and correct triangle kernels; --no-meshes skips "
               "it):\n  structures:";
  for (const auto s : verify::mesh_structures) std::cout << " " << s;
  std::cout << "\n  traversals: nearest, tight_pruning, wrong.first_leaf_hit (with wrong "
               "variants)\n  classes:";
  for (const auto c : verify::mesh_classes) std::cout << " " << c;
  const std::string meshes = verify::mesh_directory();
  std::cout << "\n  scenes:";
  for (const auto s : verify::generated_scenes) std::cout << " " << s;
  if (meshes.empty()) std::cout << " (CGAL's demo meshes were not found at build time)";
  for (const auto s : meshes.empty() ? std::span<const std::string_view>{}
                                     : std::span<const std::string_view>(verify::cgal_scenes))
    std::cout << " " << s;
  if (!meshes.empty()) std::cout << " (from " << meshes << ")";
  std::cout << ", and --mesh FILE.off\n";
  if (!fma::available())
    std::cout << "no FMA build variants: " << fma::unavailable_reason() << "\n";
  return 0;
}

struct RunOptions {
  std::string kernels = "*", classes = "*", policies = "*", out = "reports/out";
  std::uint64_t cases = default_cases, seed = verify::default_seed;
  std::uint64_t policy_cases = verify::default_policy_cases;
  unsigned threads = 0, checkpoint_seconds = 5;
  bool include_wrong = false, include_fma = false, quiet = false, no_maps = false;
  bool no_meshes = false;
  bool cases_given = false;  // --cases on the command line (else family_case_limits)
  std::uint64_t mesh_rays = verify::default_mesh_rays;
  int mesh_image = verify::default_mesh_image;
  std::vector<std::string> mesh_files;
  std::string resume;  // a directory whose checkpoint the run finishes
  std::string shard;   // "I/N": run shard I of N, write DIR/shard.json
};

// FNV-1a (64 bits) of a file's bytes, in hex: which build of a plugin a shard ran.
std::string file_digest(const fs::path& path) {
  const std::string bytes = read_text(path);
  std::uint64_t h = 0xcbf29ce484222325u;
  for (const unsigned char c : bytes) h = (h ^ c) * 0x100000001b3u;
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}

// The loaded plugins, for a shard file: merge refuses shards of other plugins or builds.
nlohmann::json plugins_json() {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& p : plugin::loaded())
    out.push_back({{"path", p.path},
                   {"name", p.name},
                   {"version", p.version},
                   {"digest", file_digest(p.path)}});
  return out;
}

// SIGINT or SIGTERM asks the campaign to stop between units, its checkpoint kept; a
// second one is the default action (the checkpoint stays consistent either way).
std::atomic<bool> interrupt_requested{false};
extern "C" void on_interrupt(int signal) {
  interrupt_requested = true;
  std::signal(signal, SIG_DFL);
}

// Whether some selected kernel's family has some selected class.
bool any_kernel_has_a_class(const std::vector<std::string>& kernels,
                            const std::vector<std::string>& classes) {
  for (const auto* f : verify::families())
    for (const auto& v : f->variants())
      if (std::find(kernels.begin(), kernels.end(), v.name) != kernels.end())
        for (const auto& c : classes)
          if (f->has_class(c)) return true;
  return false;
}

// The campaign a checkpoint is of (DIR/.checkpoint/campaign.json), to be finished.
verify::CampaignConfig campaign_from_checkpoint(const fs::path& dir) {
  const fs::path file = verify::checkpoint_dir(dir) / "campaign.json";
  std::error_code ec;
  if (!fs::exists(file, ec))
    throw UsageError("--resume " + dir.string() + ": no checkpoint there (" + file.string() +
                     " is missing: the run finished, or never started)");
  const auto j = read_json(file);
  try {
    return verify::campaign_from_identity(j);
  } catch (const nlohmann::json::exception& e) {
    throw UsageError(file.string() + " is not a checkpoint: " + e.what());
  } catch (const std::invalid_argument& e) {
    throw UsageError(file.string() + " is not a checkpoint: " + e.what());
  }
}

// The campaign the flags select.
verify::CampaignConfig campaign_from_flags(const RunOptions& o) {
  verify::CampaignConfig cfg;
  cfg.seed = o.seed;
  cfg.cases_per_class = o.cases;
  cfg.family_case_limits = !o.cases_given;
  cfg.ulp_maps = !o.no_maps;
  cfg.meshes = !o.no_meshes;
  cfg.mesh_rays = o.mesh_rays;
  cfg.mesh_image = o.mesh_image;
  cfg.mesh_files = o.mesh_files;
  // Read now, so that a bad mesh is refused before the campaign runs, not after it.
  for (const auto& f : o.mesh_files) try {
      verify::scene_from_file(f);
    } catch (const oracle::MeshError& e) {
      throw UsageError(std::string("--mesh ") + e.what());
    }
  try {
    cfg.kernels = verify::select_kernels({o.kernels, o.include_wrong, o.include_fma});
  } catch (const verify::SelectionError& e) {
    throw UsageError(e.what());
  }
  std::vector<std::string> known_classes;
  for (const auto* f : verify::families())
    for (auto c : f->classes())
      if (std::find(known_classes.begin(), known_classes.end(), c) == known_classes.end())
        known_classes.emplace_back(c);
  cfg.classes = verify::select_names("--classes", o.classes, known_classes);
  if (!any_kernel_has_a_class(cfg.kernels, cfg.classes))
    throw UsageError("no selected kernel has a selected class (--kernels \"" + o.kernels +
                     "\", --classes \"" + o.classes +
                     "\"): see rayrobust list for each "
                     "family's classes");
  if (o.policies != "none") {
    std::vector<std::string> names;
    for (const auto& name : verify::all_policies(true)) {
      const bool wrong = name.find("wrong") != std::string::npos;
      if (!wrong || o.include_wrong || o.policies.find("wrong") != std::string::npos)
        names.push_back(name);
    }
    cfg.policies = verify::select_names("--policies", o.policies, names);
  }
  cfg.policy_cases = o.policy_cases;
  return cfg;
}

// Runs `cfg` with its checkpoint in `out` and writes out/results.json; the results, or
// nothing when interrupted (its status then in *status).
std::optional<nlohmann::json> run_into(verify::CampaignConfig& cfg, const cli::OutputDir& out,
                                       bool quiet, unsigned checkpoint_seconds, int* status) {
  cfg.checkpoint = verify::checkpoint_dir(out.path());
  cfg.checkpoint_seconds = checkpoint_seconds;
  ProgressBar bar(!quiet && isatty(STDERR_FILENO));
  cfg.progress = [&](std::uint64_t d, std::uint64_t t) { bar(d, t); };
  cfg.interrupted = [] { return interrupt_requested.load(); };
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
  verify::CampaignResult result;
  try {
    result = verify::run_campaign(cfg);
  } catch (const verify::CampaignInterrupted& e) {
    std::cerr << "\nrayrobust: interrupted with " << e.units_done << " of " << e.units
              << " chunks done; the finished ones are kept. Resume with: rayrobust run "
                 "--resume "
              << out.path().string() << "\n";
    *status = 130;
    return std::nullopt;
  } catch (const verify::CheckpointError& e) {
    throw UsageError(e.what());
  } catch (const std::exception& e) {
    // A failure mid-way (a full disk, a thread that cannot start) keeps what was finished.
    std::error_code ec;
    if (fs::exists(cfg.checkpoint / "campaign.json", ec))
      throw UsageError(std::string(e.what()) + "; the chunks finished so far are kept: " +
                       "resume with rayrobust run --resume " + out.path().string());
    throw;
  }
  if (cfg.sharded) {
    // A shard: its groups whole, for rayrobust merge (verify/shard.hpp).
    out.write({{"shard.json", verify::shard_json(cfg, result, plugins_json()).dump() + "\n"}});
    std::error_code ec;
    fs::remove_all(cfg.checkpoint, ec);
    std::cerr << "rayrobust: shard " << cfg.shard_index + 1 << " of " << cfg.shard_count << ", "
              << result.wall_seconds << " s; wrote " << (out.path() / "shard.json").string()
              << "\n";
    return nlohmann::json();
  }
  const fs::path path = out.path() / "results.json";
  auto results = verify::results_json(cfg, result);
  out.write({{"results.json", verify::results_text(results)}});
  std::error_code ec;
  fs::remove_all(cfg.checkpoint, ec);  // the results are written: nothing to resume
  std::uint64_t broken = 0;
  for (const auto& c : result.claims) broken += c.broken ? 1 : 0;
  std::cerr << "rayrobust: " << result.tallies.size() << " tallies, " << broken
            << " broken claims, " << result.ulp_maps.size() << " ULP maps ("
            << result.ulp_map_seconds << " s), "
            << (result.meshes
                    ? std::to_string(result.meshes->structures.size()) + " mesh-level tallies (" +
                          std::to_string(result.meshes->seconds) + " s), "
                    : std::string())
            << result.wall_seconds << " s; wrote " << path.string() << "\n";
  return results;
}

int cmd_run(const RunOptions& o) {
  verify::CampaignConfig cfg =
      o.resume.empty() ? campaign_from_flags(o) : campaign_from_checkpoint(o.resume);
  if (!o.shard.empty()) try {
      verify::parse_shard(o.shard, cfg);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--shard: ") + e.what());
    }
  cfg.threads = o.threads;
  // The output directory is taken (created, checked writable, locked) before the
  // campaign runs, not after. Finished work is checkpointed in it as the run goes.
  const cli::OutputDir out(o.resume.empty() ? o.out : o.resume);
  cfg.resume = !o.resume.empty();
  int status = 0;
  run_into(cfg, out, o.quiet, o.checkpoint_seconds, &status);
  return status;
}

// rayrobust merge DIR... -o OUT: the shards (rayrobust run --shard I/N) added into the
// results.json of the unsharded run (verify/shard.hpp). The shards are read one at a time;
// nothing is written unless all of them belong together and none is missing.
int cmd_merge(const std::vector<std::string>& inputs, const std::string& out_dir) {
  const cli::OutputDir out(out_dir);
  verify::ShardMerger merger;
  bool first = true;
  for (const auto& in : inputs) {
    std::error_code ec;
    const fs::path file = fs::is_directory(in, ec) ? fs::path(in) / "shard.json" : fs::path(in);
    if (!fs::exists(file, ec))
      throw UsageError("merge: " + in +
                       " has no shard.json (write shards with rayrobust run --shard I/N)");
    auto shard = read_json(file);
    if (first) {
      verify::check_shard_header(shard, file.string());
      // The plugins the shards ran, loaded from where they ran, if they are the same build.
      const auto plugins = shard.value("plugins", nlohmann::json::array());
      for (const auto& p : plugins) {
        const std::string path = p.is_object() ? p.value("path", std::string()) : "";
        if (path.empty() || !fs::exists(path, ec))
          throw UsageError("merge: the shards ran the plugin \"" + path + "\", which is not here");
        if (file_digest(path) != p.value("digest", std::string()))
          throw UsageError("merge: the plugin " + path +
                           " is not the build the shards ran (its digest differs)");
        plugin::load(path);
      }
      first = false;
    }
    merger.add(std::move(shard), file.string());
  }
  const auto results = merger.results();
  out.write({{"results.json", verify::results_text(results)}});
  std::cerr << "rayrobust: merged " << inputs.size() << " shards; wrote "
            << (out.path() / "results.json").string() << "\n";
  return 0;
}

struct CheckArgs {
  RunOptions run;
  std::string budget, junit;
};

// A CI gate over the plugins' kernels (verify/gate.hpp): 0 when every claim and budget
// holds, 1 with one line per failure otherwise.
int cmd_check(CheckArgs a) {
  std::vector<verify::Budget> budgets;
  if (!a.budget.empty()) {
    const auto file = read_json(a.budget);
    try {
      budgets = verify::read_budgets(file);
    } catch (const verify::BudgetError& e) {
      throw UsageError(a.budget + ": " + e.what());
    }
  }
  if (a.run.kernels.empty()) {
    // Every kernel of the plugins given.
    for (const auto& p : plugin::loaded())
      for (const auto& k : p.kernels) a.run.kernels += (a.run.kernels.empty() ? "" : ",") + k;
    if (a.run.kernels.empty())
      throw UsageError("check needs --plugin PATH.so (or --kernels for built-in kernels)");
  }
  verify::CampaignConfig cfg = campaign_from_flags(a.run);
  cfg.threads = a.run.threads;
  const cli::OutputDir out(a.run.out);
  // A directory the JUnit file cannot be written to is refused before the campaign, not
  // after it.
  std::optional<cli::OutputDir> junit_elsewhere;
  if (!a.junit.empty()) {
    if (fs::path(a.junit).filename().empty()) throw UsageError("--junit needs a file name");
    fs::path parent = fs::path(a.junit).parent_path();
    if (parent.empty()) parent = ".";
    std::error_code ec;
    if (fs::weakly_canonical(parent, ec) != fs::weakly_canonical(out.path(), ec))
      junit_elsewhere.emplace(parent);
  }
  int status = 0;
  const auto t0 = std::chrono::steady_clock::now();
  const auto results = run_into(cfg, out, a.run.quiet, a.run.checkpoint_seconds, &status);
  if (!results) return status;
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto checks = verify::gate_checks(*results, cfg.kernels, budgets);
  std::size_t failed = 0;
  for (const auto& c : checks)
    if (!c.passed) {
      ++failed;
      std::cout << verify::failure_line(c) << "\n";
    }
  if (!a.junit.empty())
    (junit_elsewhere ? *junit_elsewhere : out)
        .write({{fs::path(a.junit).filename().string(), verify::junit_xml(checks, seconds)}});
  std::cerr << "rayrobust check: " << checks.size() << " checks, " << failed << " failed ("
            << cfg.kernels.size() << " kernels, " << cfg.cases_per_class
            << " cases per class and scalar)\n";
  return failed ? 1 : 0;
}

// Runs `python script plots.json outdir [--svg]`; its progress goes to our stderr. Returns
// the exit status (127: could not run it).
int run_plotter(const std::string& python, const std::string& script, const fs::path& specs,
                const fs::path& outdir, bool svg) {
  const pid_t pid = fork();
  if (pid < 0) return 127;
  if (pid == 0) {
    const std::string a = specs.string(), b = outdir.string();
    execl(python.c_str(), python.c_str(), script.c_str(), a.c_str(), b.c_str(),
          svg ? "--svg" : static_cast<char*>(nullptr), static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return 127;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

int cmd_report(const std::string& dir, bool plots, bool svg, const std::string& python) {
  const cli::OutputDir out(dir);  // no run or other report writes here meanwhile
  const fs::path in = fs::path(dir) / "results.json";
  const auto results = read_json(in);
  report::ReportDoc doc;
  try {
    doc = report::build_report(results);
  } catch (const report::ResultsFormatError& e) {
    throw UsageError(in.string() + ": " + e.what());
  }
  // The mutation score, where tests/mutation/mutate.py --out DIR wrote one: before the
  // environment, the last section.
  const fs::path mutation = fs::path(dir) / "mutation.json";
  if (fs::exists(mutation)) {
    const auto m = read_json(mutation);
    try {
      auto section = report::read_results([&] { return report::mutation_section(m); });
      doc.sections.insert(doc.sections.end() - 1, std::move(section));
    } catch (const report::ResultsFormatError& e) {
      throw UsageError(mutation.string() + ": " + e.what());
    }
  }
  // Plots: specifications out, PNG (and with --svg SVG) back; a missing plotter loses only
  // images.
  const fs::path plot_dir = fs::path(dir) / "plots";
  std::map<std::string, bool> drawn;
  std::map<std::string, std::string> png;
  const auto images = doc.images();
  fs::create_directories(plot_dir);
  for (const auto* i : images)
    for (const char* ext : {".png", ".svg"}) fs::remove(plot_dir / (i->name + ext));
  if (plots && !images.empty()) {
    nlohmann::json specs = nlohmann::json::array();
    for (const auto* i : images) specs.push_back({{"name", i->name}, {"spec", i->spec}});
    const fs::path spec_file = plot_dir / "plots.json";
    out.write({{"plots/plots.json", specs.dump() + "\n"}});
    const std::string script = RAYROBUST_PLOT_SCRIPT;
    int status = 127;
    if (!fs::exists(python))
      std::cerr << "rayrobust: plots skipped: no " << python
                << " (Debian's python3 with python3-matplotlib)\n";
    else if (!fs::exists(script))
      std::cerr << "rayrobust: plots skipped: the plotter " << script << " is missing\n";
    else
      status = run_plotter(python, script, spec_file, plot_dir, svg);
    if (status == 3)
      std::cerr << "rayrobust: plots skipped: matplotlib is missing (install Debian's "
                   "python3-matplotlib); "
                   "the report is written without images\n";
    else if (status != 0 && status != 127)
      std::cerr << "rayrobust: some plots failed (plotter exit status " << status
                << "); the others are kept\n";
  }
  for (const auto* i : images) {
    const auto p = plot_dir / (i->name + ".png");
    drawn[i->name] = fs::exists(p) && (!svg || fs::exists(plot_dir / (i->name + ".svg")));
    if (drawn[i->name]) png[i->name] = read_text(p);
  }
  // The two documents together or neither (the plots they name are already in place).
  out.write({{"report.md", report::render_markdown(doc, drawn, svg)},
             {"index.html", report::render_html(doc, png)}});
  const fs::path html = fs::path(dir) / "index.html";
  std::cout << html.string() << "\n";
  return 0;
}

int cmd_recommend(const std::string& dir, const std::string& kernel, const std::string& scale) {
  const fs::path in = fs::path(dir) / "results.json";
  const auto results = read_json(in);
  report::RecommendOptions opt;
  opt.kernel = kernel;
  if (!scale.empty()) {
    // A scale is 2^k: accept "2^-20", "-20" or a power of two such as 0.0625.
    std::string s = scale.rfind("2^", 0) == 0 ? scale.substr(2) : scale;
    try {
      std::size_t used = 0;
      const double v = std::stod(s, &used);
      if (used != s.size()) throw std::invalid_argument(s);
      int k = 0;
      if (scale.rfind("2^", 0) == 0 ||
          (v == std::floor(v) && std::abs(v) <= 64 && s.find('.') == std::string::npos))
        k = int(v);
      else if (v > 0 && std::frexp(v, &k) == 0.5)
        k = k - 1;
      else
        throw std::invalid_argument(s);
      opt.scale_log2 = k;
    } catch (const std::exception&) {
      throw UsageError("--scale must be a power of two: 2^k, k, or its value (\"" + scale + "\")");
    }
  }
  std::vector<report::Recommendation> recs;
  try {
    recs = report::recommend(results, opt);
  } catch (const report::ResultsFormatError& e) {
    throw UsageError(in.string() + ": " + e.what());
  } catch (const nlohmann::json::exception& e) {
    throw UsageError(in.string() + ": " + e.what());
  }
  if (recs.empty())
    throw UsageError(in.string() + ": no secondary-ray results" +
                     (kernel.empty() ? "" : " for " + kernel) +
                     (opt.scale_log2 ? " at scale 2^" + std::to_string(*opt.scale_log2) : "") +
                     " (run with the secondary class and policies)");
  std::cout << report::recommend_markdown(recs);
  return 0;
}

// "triangle, sphere, ...": the families, for messages.
std::string family_names() {
  std::string names;
  for (const auto* f : verify::families())
    names += (names.empty() ? "" : ", ") + std::string(f->name());
  return names;
}

int cmd_replay(const std::string& file, const std::string& family_name, std::uint64_t seed,
               const std::string& cls, std::int64_t index, const std::string& scalar) {
  nlohmann::json case_file;
  if (!file.empty()) {
    case_file = read_json(file, /*case_file=*/true);
    if (case_file.is_object() && case_file.contains("input"))
      case_file = case_file["input"];  // a worst-case record
  } else {
    if (cls.empty() || index < 0)
      throw UsageError("replay needs CASE.json, or --family, --class and --index (with --seed)");
    if (family_name.empty())
      throw UsageError("replay --class needs --family (" + family_names() + ")");
    const auto* family = verify::find_family(family_name);
    if (!family) throw UsageError("unknown family \"" + family_name + "\" (see rayrobust list)");
    if (!family->has_class(cls))
      throw UsageError("family " + family_name + " has no class \"" + cls +
                       "\" (see rayrobust list)");
    if (scalar != "float" && scalar != "double")
      throw UsageError("--scalar must be float or double");
    case_file = family->case_json(seed, cls, std::uint64_t(index), scalar);
  }
  const std::string where = file.empty() ? std::string("generated case") : file;
  if (case_file.is_object() && case_file.contains("family") && case_file["family"] == "mesh") {
    // a mesh-level ray (results.json's "meshes" examples)
    std::ostringstream out;
    try {
      verify::replay_mesh_ray(case_file, out);
    } catch (const verify::CaseFormatError& e) {
      throw UsageError(where + ": " + e.what());
    } catch (const oracle::MeshError& e) {
      throw UsageError(where + ": " + e.what());
    }
    std::cout << out.str();
    return 0;
  }
  if (!case_file.is_object() || !case_file.contains("family") || !case_file["family"].is_string())
    throw UsageError(where + ": the case names no \"family\" (" + family_names() + ")");
  const std::string name = case_file["family"].get<std::string>();
  const auto* family = verify::find_family(name);
  if (!family)
    throw UsageError(where + ": unknown family \"" + name + "\" (" + family_names() + ")");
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

struct HistogramArgs {
  std::string families = "*", classes = "*", scalar = "double";
  std::uint64_t seed = verify::default_seed, cases = 10000, bin = 4;
};

// The bin of width w holding binary exponent k: [w floor(k / w), w floor(k / w) + w - 1].
int bin_start(int k, int w) { return (k >= 0 ? k / w : -((-k + w - 1) / w)) * w; }

// What the generators draw, per family over the selected classes: exact t and direction
// lengths by binary exponent, in bins of `bin` exponents.
int cmd_histogram(const HistogramArgs& a) {
  if (a.scalar != "float" && a.scalar != "double")
    throw UsageError("--scalar must be float or double");
  std::vector<std::string> family_list;
  for (const auto* f : verify::families()) family_list.emplace_back(f->name());
  const auto chosen = verify::select_names("--family", a.families, family_list);
  std::vector<std::string> all_classes;
  for (const auto* f : verify::families())
    for (const auto c : f->classes())
      if (c != "secondary" &&
          std::find(all_classes.begin(), all_classes.end(), c) == all_classes.end())
        all_classes.emplace_back(c);
  const auto classes = verify::select_names("--classes", a.classes, all_classes);
  const int w = static_cast<int>(a.bin);
  for (const auto& name : chosen) {
    const auto* family = verify::find_family(name);
    verify::CaseHistograms h;
    std::string used;
    for (const auto& cls : classes) {
      if (!family->has_class(cls)) continue;
      h.merge(family->case_histograms(a.seed, a.scalar, cls, a.cases));
      used += (used.empty() ? "" : ", ") + cls;
    }
    std::cout << "family " << name << " (" << a.scalar << ", seed " << a.seed << ", " << a.cases
              << " cases per class: " << (used.empty() ? "no selected class" : used) << ")\n";
    if (used.empty()) continue;
    std::map<int, std::pair<std::uint64_t, std::uint64_t>> rows;
    for (const auto& [k, n] : h.t_log2) rows[bin_start(k, w)].first += n;
    for (const auto& [k, n] : h.direction_log2) rows[bin_start(k, w)].second += n;
    std::cout << "  binary exponent      exact t   |direction|\n";
    for (const auto& [k, n] : rows) {
      std::ostringstream label;
      label << k;
      if (w > 1) label << " .. " << k + w - 1;
      std::cout << "  " << std::left << std::setw(16) << label.str() << std::right << std::setw(12)
                << n.first << std::setw(14) << n.second << "\n";
    }
    std::cout << "  cases " << h.cases << ", with an exact t ahead " << h.with_t
              << ", zero or non-finite directions " << h.zero_directions << "\n";
  }
  return 0;
}

// A whole number from `low` to `high` in decimal digits, checked on the text before
// CLI11 converts it: CLI11 2.1 reads "-1" into an unsigned option as 2^64-1, saturates
// 10^20 to 2^64-1, and takes "" as 0.
CLI::Validator whole_number(std::uint64_t low, std::uint64_t high) {
  const std::string range = std::to_string(low) + " to " + std::to_string(high);
  return CLI::Validator(
      [=](std::string& v) -> std::string {
        std::uint64_t x = 0;
        const char* end = v.data() + v.size();
        const auto [stop, ec] = std::from_chars(v.data(), end, x);
        if (v.empty() || ec == std::errc::invalid_argument || stop != end)
          return "\"" + v + "\" is not a whole number (decimal digits, from " + range + ")";
        if (ec == std::errc::result_out_of_range || x < low || x > high)
          return v + " is out of range (from " + range + ")";
        return {};
      },
      "INT in [" + std::to_string(low) + ", " + std::to_string(high) + "]");
}

// The most cases per class a run may ask for (2^40): case indices and every count stay
// far from wrapping, whatever the number of kernels and classes.
constexpr std::uint64_t max_cases = std::uint64_t(1) << 40;
constexpr std::uint64_t any_uint64 = std::numeric_limits<std::uint64_t>::max();

// The options that choose a campaign's cases, policies and threads: run's and check's.
void add_campaign_options(CLI::App* cmd, RunOptions& run) {
  cmd->add_option("--classes", run.classes, "comma-separated globs of class names")
      ->capture_default_str();
  cmd->add_option("--cases", run.cases, "cases per class and scalar")
      ->capture_default_str()
      ->check(whole_number(1, max_cases));
  cmd->add_option("--seed", run.seed, "campaign seed")
      ->capture_default_str()
      ->check(whole_number(0, any_uint64));
  cmd->add_option("--threads", run.threads, "worker threads (0: all cores)")
      ->capture_default_str()
      ->check(whole_number(0, verify::max_threads));
  cmd->add_option("--policies", run.policies, "comma-separated globs of policy names, or none")
      ->capture_default_str();
  cmd->add_option(
         "--policy-cases", run.policy_cases,
         "cases per class and scalar that every policy point runs (and the secondary class has)")
      ->capture_default_str()
      ->check(whole_number(0, max_cases));
  cmd->add_flag("-q,--quiet", run.quiet, "no progress bar");
}

CLI::App* add_run(CLI::App& app, RunOptions& run) {
  auto* cmd = app.add_subcommand("run", "run a campaign and write DIR/results.json");
  cmd->add_option("--kernels", run.kernels, "comma-separated globs of kernel names")
      ->capture_default_str();
  add_campaign_options(cmd, run);
  cmd->add_option("-o,--out", run.out, "output directory")->capture_default_str();
  cmd->add_flag("--include-wrong", run.include_wrong,
                "also run the deliberately wrong variants (and policies)");
  cmd->add_flag("--no-maps", run.no_maps,
                "skip the ULP-grid maps of the triangle and sphere kernels");
  cmd->add_flag("--no-meshes", run.no_meshes,
                "skip the mesh level (acceleration structures over whole meshes)");
  cmd->add_option("--mesh-rays", run.mesh_rays,
                  "mesh level: rays per scene, class and scalar (the camera class has "
                  "--mesh-image squared)")
      ->capture_default_str()
      ->check(whole_number(1, std::uint64_t(1) << 30));
  cmd->add_option("--mesh-image", run.mesh_image,
                  "mesh level: the camera's pixels per side (its outcome images)")
      ->capture_default_str()
      ->check(whole_number(1, 4096));
  cmd->add_option("--mesh", run.mesh_files, "mesh level: also this closed OFF mesh (repeatable)");
  cmd->add_flag("--fma", run.include_fma,
                "also run the FMA build of the selected kernels (name@fma; needs a CPU with FMA)");
  cmd->add_option("--resume", run.resume,
                  "finish the interrupted run whose output directory is DIR (its campaign "
                  "comes from DIR's checkpoint; only --threads, --checkpoint-seconds and -q "
                  "may be given with it)");
  cmd->add_option("--shard", run.shard,
                  "I/N: run shard I of N of the campaign (1 <= I <= N) and write DIR/shard.json "
                  "for rayrobust merge");
  cmd->add_option("--checkpoint-seconds", run.checkpoint_seconds,
                  "the least time between two checkpoints of a thread's finished work")
      ->capture_default_str()
      ->check(whole_number(0, 3600));
  return cmd;
}

CLI::App* add_check(CLI::App& app, CheckArgs& check) {
  auto* cmd = app.add_subcommand(
      "check",
      "a CI gate: run a campaign sized for CI over the plugins' kernels; exit 0 when every claim "
      "and budget holds, 1 (one line per failure) when not");
  auto& run = check.run;
  run.kernels = "";
  run.cases = 20000;
  run.policies = "tmin_abs,tmin_rel";
  run.policy_cases = 2000;
  run.no_maps = true;
  run.no_meshes = true;
  run.out = "reports/check";
  cmd->add_option("--kernels", run.kernels,
                  "comma-separated globs of kernel names (default: every kernel of the plugins)");
  add_campaign_options(cmd, run);
  cmd->add_option("-o,--out", run.out, "where the results go (DIR/results.json)")
      ->capture_default_str();
  cmd->add_option("--budget", check.budget,
                  "a budget file: the largest rate of each outcome per kernel and class "
                  "(reports/budget.schema.json)");
  cmd->add_option("--junit", check.junit, "also write the checks as JUnit XML to this file");
  return cmd;
}

struct ReportArgs {
  std::string dir = "reports/out", python = RAYROBUST_PYTHON;
  bool no_plots = false, svg = false;
};

CLI::App* add_report(CLI::App& app, ReportArgs& report) {
  auto* cmd = app.add_subcommand(
      "report", "write DIR/index.html, DIR/report.md and DIR/plots/ from DIR/results.json");
  cmd->add_option("dir", report.dir, "results directory")->capture_default_str();
  cmd->add_flag("--no-plots", report.no_plots, "write the report without drawing plots");
  cmd->add_flag("--svg", report.svg, "also write each plot as SVG (plots/<name>.svg)");
  cmd->add_option("--python", report.python, "the Python interpreter that has matplotlib")
      ->capture_default_str();
  return cmd;
}

struct RecommendArgs {
  std::string dir = "reports/out", kernel, scale;
};

CLI::App* add_recommend(CLI::App& app, RecommendArgs& recommend) {
  auto* cmd = app.add_subcommand(
      "recommend",
      "per kernel and policy: the smallest parameter with no self-hit, and what it costs");
  cmd->add_option("dir", recommend.dir, "results directory")->capture_default_str();
  cmd->add_option("--kernel", recommend.kernel, "only this kernel variant");
  cmd->add_option("--scale", recommend.scale, "only this scene scale (2^k, from 2^-20 to 2^30)");
  return cmd;
}

struct ReplayArgs {
  std::string file, cls, scalar = "double", family;
  std::uint64_t seed = 1;
  std::int64_t index = -1;
};

CLI::App* add_replay(CLI::App& app, ReplayArgs& replay) {
  auto* cmd = app.add_subcommand("replay", "run every kernel on one case beside the exact answer");
  cmd->add_option("case", replay.file, "a case JSON file (or a worst-case record)");
  cmd->add_option("--family", replay.family, "regenerate a campaign case: family");
  cmd->add_option("--seed", replay.seed, "regenerate a campaign case: seed")
      ->check(whole_number(0, any_uint64));
  cmd->add_option("--class", replay.cls, "... class");
  cmd->add_option("--index", replay.index, "... index")
      ->check(whole_number(0, std::numeric_limits<std::int64_t>::max()));
  cmd->add_option("--scalar", replay.scalar, "... scalar (float or double)");
  return cmd;
}

CLI::App* add_histogram(CLI::App& app, HistogramArgs& h) {
  auto* cmd = app.add_subcommand(
      "histogram", "what the generators draw: exact t and direction lengths, by binary exponent");
  cmd->add_option("--family", h.families, "comma-separated globs of family names")
      ->capture_default_str();
  cmd->add_option("--classes", h.classes, "comma-separated globs of class names")
      ->capture_default_str();
  cmd->add_option("--cases", h.cases, "cases per class")
      ->capture_default_str()
      ->check(whole_number(1, max_cases));
  cmd->add_option("--seed", h.seed, "campaign seed")
      ->capture_default_str()
      ->check(whole_number(0, any_uint64));
  cmd->add_option("--scalar", h.scalar, "float or double")->capture_default_str();
  cmd->add_option("--bin", h.bin, "binary exponents per row")
      ->capture_default_str()
      ->check(whole_number(1, 64));
  return cmd;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "rayrobust: where, how often and how badly float ray intersection kernels are wrong"};
  app.require_subcommand(1);
  std::vector<std::string> plugins;
  bool list_claims = false;
  auto* list_cmd = app.add_subcommand("list", "kernel variants and case classes");
  list_cmd->add_flag("--claims", list_claims,
                     "the claim catalogue, which plugins name claims from");
  RunOptions run;
  ReportArgs report;
  RecommendArgs recommend;
  ReplayArgs replay;
  auto* run_cmd = add_run(app, run);
  auto* report_cmd = add_report(app, report);
  auto* recommend_cmd = add_recommend(app, recommend);
  auto* replay_cmd = add_replay(app, replay);
  HistogramArgs histogram;
  auto* histogram_cmd = add_histogram(app, histogram);
  CheckArgs check;
  auto* check_cmd = add_check(app, check);
  std::vector<std::string> merge_inputs;
  std::string merge_out;
  auto* merge_cmd = app.add_subcommand(
      "merge", "add the shards of a campaign (rayrobust run --shard I/N) into one results.json");
  merge_cmd
      ->add_option("shards", merge_inputs, "the shards' output directories (or shard.json files)")
      ->required();
  merge_cmd->add_option("-o,--out", merge_out, "output directory of the merged results.json")
      ->required();
  for (auto* cmd : {list_cmd, run_cmd, replay_cmd, check_cmd})
    cmd->add_option("--plugin", plugins,
                    "a plugin (include/rayrobust/plugin.h) whose kernels join the built-in ones; "
                    "repeatable");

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
    for (const auto& path : plugins) plugin::load(path);
  } catch (const plugin::PluginError& e) {
    std::cerr << "rayrobust: error: " << e.what() << "\n";
    return 2;
  }
  try {
    if (app.got_subcommand("list")) return list_claims ? cmd_list_claims() : cmd_list();
    if (run_cmd->parsed()) {
      if (!run.resume.empty())
        for (const char* flag :
             {"--kernels", "--classes", "--cases", "--seed", "--policies", "--policy-cases",
              "--include-wrong", "--fma", "--no-maps", "--no-meshes", "--mesh-rays", "--mesh-image",
              "--mesh", "--out", "--shard"})
          if (run_cmd->count(flag) > 0)
            throw UsageError(std::string("--resume takes the campaign from its checkpoint: ") +
                             flag + " cannot be given with it");
      run.cases_given = run_cmd->count("--cases") > 0;
      return cmd_run(run);
    }
    if (check_cmd->parsed()) return cmd_check(check);
    if (merge_cmd->parsed()) return cmd_merge(merge_inputs, merge_out);
    if (report_cmd->parsed())
      return cmd_report(report.dir, !report.no_plots, report.svg, report.python);
    if (recommend_cmd->parsed())
      return cmd_recommend(recommend.dir, recommend.kernel, recommend.scale);
    if (histogram_cmd->parsed()) return cmd_histogram(histogram);
    if (replay_cmd->parsed())
      return cmd_replay(replay.file, replay.family, replay.seed, replay.cls, replay.index,
                        replay.scalar);
  } catch (const UsageError& e) {
    std::cerr << "rayrobust: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "rayrobust: error: " << e.what() << "\n";
    return 2;
  }
  return 2;
}
