// \brief libFuzzer target for `bubblesim info FILE.vdb` (tools/fuzz.sh, docs/reliability.md): any
// bytes, written to a file, go through describeVdbFile, the structural walk and then OpenVDB. A
// rejection must be an InputError or IoError with a short message (a message that quotes the
// file's bytes at length is a bug); any other exception, a crash, a hang or an allocation past
// libFuzzer's memory limit is a bug. Frames that bubblesim writes (tests/fuzz/vdb_seeds/) seed it.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <sstream>
#include <string>

#include "core/io/io_error.h"
#include "core/io/vdb_info.h"
#include "core/scene/scene_source.h"

namespace {

// Longer than any message describeVdbFile builds from its own words and a path.
constexpr std::size_t kLongestMessage = 600;

[[noreturn]] void bug(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_vdb_info: %s: %s\n", what, detail.substr(0, 2000).c_str());
  std::abort();
}

void requireShortMessage(const std::exception& e) {
  const std::string message = e.what();
  if (message.empty()) bug("an error without a message", "");
  if (message.size() > kLongestMessage) bug("an error message of more than 600 characters", message);
}

const std::string& inputPath() {
  static const std::string path = "/tmp/fuzz_vdb_info." + std::to_string(::getpid()) + ".vdb";
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  {
    std::ofstream file(inputPath(), std::ios::binary | std::ios::trunc);
    file.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!file) bug("cannot write the input file", inputPath());
  }
  std::ostringstream out;
  try {
    bubblesim::describeVdbFile(inputPath(), out);
  } catch (const bubblesim::IoError& e) {
    requireShortMessage(e);
  } catch (const bubblesim::InputError& e) {
    requireShortMessage(e);
  } catch (const std::exception& e) {
    bug("an exception that is neither IoError nor InputError escaped", e.what());
  } catch (...) {
    bug("a non-standard exception escaped", "");
  }
  return 0;
}
