// libFuzzer entry for readTrajectory: any bytes give epochs, warnings or an InputError; nothing
// else may escape, and nothing may crash or hang.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "common/diagnostics.h"
#include "solution/readers.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  canyon::Diagnostics diag;
  try {
    canyon::readTrajectory(in, "fuzz", diag);
  } catch (const canyon::InputError&) {
  }
  return 0;
}
