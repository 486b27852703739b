// The fuzz target's driver without libFuzzer: seeded random inputs (random
// lengths and bytes, so every decoding path is reached) fed to
// LLVMFuzzerTestOneInput() until a number of runs or of seconds is reached.
//
//   LeavenFuzz [-seed=N] [-runs=N] [-max_total_time=SECONDS] [input files...]
//
// With files it runs each of them once (a reproducer from libFuzzer).
// The options are libFuzzer's names, so the test runs either build alike.

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

int main(int argc, char** argv) {
  std::uint64_t seed = 1;
  long long runs = -1;
  double seconds = 10.0;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("-seed=", 0) == 0)
      seed = std::strtoull(a.c_str() + 6, nullptr, 10);
    else if (a.rfind("-runs=", 0) == 0)
      runs = std::strtoll(a.c_str() + 6, nullptr, 10);
    else if (a.rfind("-max_total_time=", 0) == 0)
      seconds = std::strtod(a.c_str() + 16, nullptr);
    else if (a.rfind("-", 0) == 0)
      std::fprintf(stderr, "LeavenFuzz: ignoring %s\n", a.c_str());
    else
      files.push_back(a);
  }
  if (!files.empty()) {
    for (const std::string& f : files) {
      std::ifstream in(f, std::ios::binary);
      const std::vector<std::uint8_t> data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      LLVMFuzzerTestOneInput(data.data(), data.size());
      std::printf("LeavenFuzz: ran %s\n", f.c_str());
    }
    return 0;
  }
  std::mt19937_64 rng(seed);
  const auto start = std::chrono::steady_clock::now();
  long long done = 0;
  std::vector<std::uint8_t> data;
  while (runs < 0 || done < runs) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (elapsed >= seconds)
      break;
    data.resize(std::uniform_int_distribution<std::size_t>(0, 512)(rng));
    for (std::uint8_t& b : data)
      b = static_cast<std::uint8_t>(rng());
    LLVMFuzzerTestOneInput(data.data(), data.size());
    ++done;
  }
  std::printf("LeavenFuzz: %lld inputs from seed %llu, no failure\n", done, static_cast<unsigned long long>(seed));
  return 0;
}
