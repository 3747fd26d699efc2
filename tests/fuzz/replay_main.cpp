// Replays fuzz inputs through the fuzz targets without libFuzzer, so the normal build's
// tests run every kept regression input (and the seed corpora) through the same entry
// points: `fuzz_replay TARGET PATH...` (files or folders of files). Exit 0 when every
// input ran to its end (a crash or a sanitizer report ends the process instead).
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

using FuzzEntry = int (*)(const std::uint8_t*, std::size_t);

#define BT_FUZZ_TARGET(name) \
  extern "C" int bt_fuzz_##name(const std::uint8_t* data, std::size_t size);
#include "tests/fuzz/fuzz_targets.inc"
#undef BT_FUZZ_TARGET

namespace {

const std::map<std::string, FuzzEntry>& targets() {
#define BT_FUZZ_TARGET(name) {#name, &bt_fuzz_##name},
  static const std::map<std::string, FuzzEntry> t = {
#include "tests/fuzz/fuzz_targets.inc"
  };
#undef BT_FUZZ_TARGET
  return t;
}

int replay(FuzzEntry f, const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  const std::string bytes = s.str();
  f(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3 || targets().count(argv[1]) == 0) {
    std::cerr << "usage: fuzz_replay TARGET PATH...; targets:";
    for (const auto& [name, f] : targets()) std::cerr << " " << name;
    std::cerr << "\n";
    return 2;
  }
  const FuzzEntry f = targets().at(argv[1]);
  long n = 0;
  for (int a = 2; a < argc; ++a) {
    const std::filesystem::path p(argv[a]);
    if (std::filesystem::is_directory(p)) {
      std::vector<std::filesystem::path> files;
      for (const auto& e : std::filesystem::directory_iterator(p)) {
        if (e.is_regular_file()) files.push_back(e.path());
      }
      std::sort(files.begin(), files.end());
      for (const auto& file : files) n += replay(f, file);
    } else if (std::filesystem::is_regular_file(p)) {
      n += replay(f, p);
    } else {
      std::cerr << "fuzz_replay: " << p.string() << ": no such file or folder\n";
      return 2;
    }
  }
  std::printf("fuzz_replay %s: %ld inputs replayed\n", argv[1], n);
  return 0;
}
