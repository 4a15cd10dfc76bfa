#pragma once
// The ROM file (HDF5, docs/rom.md "File"): a ReducedModel under /rom, written atomically (an
// interrupted write leaves no file).
#include <filesystem>

#include "softdrone/rom/reduced_model.hpp"

namespace softdrone {

void write_reduced_model(const std::filesystem::path& path, const ReducedModel& model);
// InputError naming the file if it is missing, not a ROM file, or of another format version.
ReducedModel read_reduced_model(const std::filesystem::path& path);

}  // namespace softdrone
