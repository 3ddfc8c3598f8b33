// Job checkpoints (HDF5): both readers (the whole file, and its identity and cursor alone) must
// refuse any damaged or foreign file with drumix::Error.
#include "fuzz_input.h"
#include "store/checkpoint_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = fuzz::write_input(data, size, "checkpoint.h5");
  fuzz::run([&] { store::read_checkpoint_cursor(path); });
  return fuzz::run([&] { store::read_checkpoint(path); });
}
