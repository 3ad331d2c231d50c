// libFuzzer target of the packing text reader (read_packing_text, src/packing.hpp): the input is
// the file's text. The reader may accept it or throw InputError; it must never crash, hang or
// read out of bounds (an O(N²) overlap scan on a cell the input makes narrow included).
#include "src/input_error.hpp"
#include "src/packing.hpp"

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 4096) return 0; // long files only repeat rows
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() /
      ("granwave_fuzz_packing_" + std::to_string(::getpid()) + ".txt");
  if (std::FILE* f = std::fopen(file.c_str(), "wb")) {
    std::fwrite(data, 1, size, f);
    std::fclose(f);
  } else {
    return 0;
  }
  try {
    granwave::read_packing_text(file, std::nullopt);
  } catch (const granwave::InputError&) {
  }
  return 0;
}
