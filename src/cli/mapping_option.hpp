#pragma once
// The column mapping of a recording or states file given on the command line: --columns,
// --signs, --offsets-deg, --opensim-coordinates, --side (and --resample-hz where recordings are
// read); io/column_mapping.hpp.
#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "wristlab/io/column_mapping.hpp"

namespace wristlab {
struct RecordingOptions;
}

namespace wristlab::cli {

/// The flags as given ("" or false: not given).
struct MappingFlags {
  std::string columns, signs, offsets_deg, side;
  bool opensim_coordinates = false;
  std::optional<double> resample_hz;
};

/// Adds the mapping flags to `sub`; `resample`: also --resample-hz (readers of recordings).
void add_mapping_flags(CLI::App* sub, MappingFlags& flags, bool resample);

/// Whether any of the flags was given.
bool any_mapping_flag(const MappingFlags& flags);

/// The flags over `mapping` (a flag given replaces the mapping's value). Throws InputError
/// naming the flag for a malformed list, a key given twice, and the mapping's own refusals
/// (ColumnMapping::validate()).
ColumnMapping mapping_from_flags(const MappingFlags& flags, ColumnMapping mapping = {});

/// The flags over a [recordings] table (the mapping and resample_hz).
void apply_mapping_flags(const MappingFlags& flags, RecordingOptions& options);

}  // namespace wristlab::cli
