#include "store/hdf5_support.h"

#include <fmt/format.h>

#include "core/error.h"

namespace store::hdf5 {

namespace {

herr_t collect_error(unsigned /*n*/, const H5E_error2_t* err, void* client) {
  auto* descriptions = static_cast<std::vector<std::string>*>(client);
  if (err->desc != nullptr && err->desc[0] != '\0') descriptions->emplace_back(err->desc);
  return 0;
}

}  // namespace

void silence_hdf5() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

std::vector<std::string> take_error_stack() {
  std::vector<std::string> descriptions;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, collect_error, &descriptions);
  H5Eclear2(H5E_DEFAULT);
  return descriptions;
}

void fail(const std::filesystem::path& file, const std::string& what) {
  const std::vector<std::string> descriptions = take_error_stack();
  std::string message = what;
  // The walk runs from the API call to the innermost detail; the innermost one says why (for a
  // file: errno and its text).
  if (!descriptions.empty()) message += ": " + descriptions.back();
  throw drumix::Error(file.string(), message);
}

Handle checked(hid_t id, Handle::Closer closer, const std::filesystem::path& file,
               const std::string& what) {
  if (id < 0) fail(file, what);
  return Handle(id, closer);
}

void write_scalar_attribute(hid_t object, const char* name, hid_t file_type, hid_t memory_type,
                            const void* value, const std::filesystem::path& file) {
  Handle space = checked(H5Screate(H5S_SCALAR), H5Sclose, file, "cannot describe attribute");
  Handle attribute =
      checked(H5Acreate2(object, name, file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
              file, fmt::format("cannot create attribute {}", name));
  if (H5Awrite(attribute.get(), memory_type, value) < 0) {
    fail(file, fmt::format("cannot write attribute {}", name));
  }
}

void write_string_attribute(hid_t object, const char* name, const std::string& value,
                            const std::filesystem::path& file) {
  Handle type = checked(H5Tcopy(H5T_C_S1), H5Tclose, file, "cannot make string type");
  // One byte more for the terminator: C_S1 strings are null-terminated, and without room for it
  // HDF5 readers drop the last character.
  if (H5Tset_size(type.get(), value.size() + 1) < 0) fail(file, "cannot size string type");
  write_scalar_attribute(object, name, type.get(), type.get(), value.c_str(), file);
}

}  // namespace store::hdf5
