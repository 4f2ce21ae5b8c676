// Replays a fuzz target's corpus (its seeds and every input a fuzzing run found) with the
// normal build, as a ctest: the regression test of each finding is its file in
// tests/fuzz/<target>/. Usage: fuzz_replay_<target> FOLDER...
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

int main(int argc, char** argv) {
  std::size_t replayed = 0;
  for (int i = 1; i < argc; ++i)
    for (const auto& entry : std::filesystem::directory_iterator(argv[i])) {
      std::ifstream in(entry.path(), std::ios::binary);
      const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
      std::cout << "replaying " << entry.path().filename().string() << " (" << bytes.size()
                << " bytes)\n";
      LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
      ++replayed;
    }
  std::cout << replayed << " inputs replayed\n";
  return replayed > 0 ? 0 : 1;
}
