// Replays fuzz inputs without libFuzzer (any compiler): each argument is a file or
// a directory of files, fed to LLVMFuzzerTestOneInput. ctest runs it on the corpus
// so every committed input, every crash once found, is rechecked on every run.
// `--describe DIR NAME` writes the target's DIR/NAME.dict and DIR/NAME.options instead
// (fuzz_dictionary.hpp), which the build puts beside the libFuzzer binary.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz/fuzz_counters.hpp"
#include "fuzz/fuzz_dictionary.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

int write_description(const std::filesystem::path& dir, const std::string& name) {
  const auto d = rayrobust::fuzz::describe();
  std::ofstream dict(dir / (name + ".dict"));
  dict << d.dictionary;
  std::ofstream options(dir / (name + ".options"));
  options << "[libfuzzer]\ndict = " << name << ".dict\nmax_len = " << d.max_len << "\n";
  if (!dict || !options) {
    std::fprintf(stderr, "replay: cannot write %s.dict and %s.options in %s\n", name.c_str(),
                 name.c_str(), dir.c_str());
    return 2;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  if (argc == 4 && std::string(argv[1]) == "--describe") return write_description(argv[2], argv[3]);
  std::vector<fs::path> files;
  for (int i = 1; i < argc; ++i) {
    const fs::path p(argv[i]);
    if (fs::is_directory(p)) {
      for (const auto& e : fs::recursive_directory_iterator(p))
        if (e.is_regular_file()) files.push_back(e.path());
    } else if (fs::is_regular_file(p)) {
      files.push_back(p);
    } else {
      std::fprintf(stderr, "replay: no such file or directory: %s\n", argv[i]);
      return 2;
    }
  }
  if (files.empty()) {
    std::fprintf(stderr, "replay: no inputs\n");
    return 2;
  }
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    std::ifstream in(f, std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                  std::istreambuf_iterator<char>());
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  }
  const auto& c = rayrobust::fuzz::counters();
  std::printf("replayed %zu inputs: %llu cases, %llu with non-finite input;", files.size(),
              static_cast<unsigned long long>(c.cases),
              static_cast<unsigned long long>(c.nonfinite_input));
  for (std::size_t i = 0; i < c.outcomes.size(); ++i)
    std::printf(" %s %llu", std::string(rayrobust::verify::outcome_names[i]).c_str(),
                static_cast<unsigned long long>(c.outcomes[i]));
  std::printf("\n");
  return 0;
}
