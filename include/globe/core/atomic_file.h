// Writing outputs safely: every output file is written to a temporary next to its destination and
// renamed into place only when complete, so a failure never leaves a partial file behind and an
// input is never modified.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

namespace globe {

/// Calls `write(temp_path)` to produce the file at a temporary path in the same directory, then
/// renames it to `path`. If `write` throws, the temporary is removed and the exception rethrown.
/// Throws globe::Error(IoError) if the rename fails or the destination is one of
/// `protected_inputs`.
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(const std::filesystem::path& temp)>& write);

/// Writes `contents` (text or binary bytes) atomically to `path`.
void write_string_atomically(const std::filesystem::path& path, const std::string& contents);

}  // namespace globe
