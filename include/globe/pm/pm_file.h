// The .pm file: a ProgressiveMesh (paper §3.5, Hoppe 1996) stored in a small, versioned,
// little-endian binary format (magic "GLOBEPM\0", version, counts, base mesh, vsplit records,
// attributes, PM -> input maps, FNV-1a checksum), specified byte by byte in docs/pm.md.
// Writing is atomic (temporary file + rename); reading validates everything (sizes, index ranges,
// permutations, checksum, and a replay of every vsplit) and names the first problem found.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "globe/pm/progressive_mesh.h"

namespace globe {

/// Current .pm format version written by write_progressive_mesh.
inline constexpr std::uint32_t kPmFormatVersion = 1;

/// Encodes `pm` as the bytes of a .pm file (see docs/pm.md).
std::string encode_progressive_mesh(const ProgressiveMesh& pm);

/// Decodes .pm bytes; `name` is used in error messages. Throws globe::Error(IoError) with
/// "NAME: reason" for a wrong magic, unsupported version, truncated or oversized data, a checksum
/// mismatch, or records that are inconsistent (index out of range, a vsplit that cannot apply).
ProgressiveMesh decode_progressive_mesh(std::string_view bytes, const std::string& name = "pm");

/// Writes `pm` to `path` atomically. Throws globe::Error(IoError) if the file cannot be written.
void write_progressive_mesh(const ProgressiveMesh& pm, const std::filesystem::path& path);

/// Reads and validates a .pm file. Throws globe::Error(IoError) "FILE: reason" if it cannot be
/// read or is corrupt (see decode_progressive_mesh).
ProgressiveMesh read_progressive_mesh(const std::filesystem::path& path);

}  // namespace globe
