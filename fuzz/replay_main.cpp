// Replays fuzz inputs without libFuzzer (any compiler): each argument is a file or
// a directory of files, fed to LLVMFuzzerTestOneInput. ctest runs it on the corpus
// so every committed input, every crash once found, is rechecked on every run.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "fuzz/fuzz_counters.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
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
