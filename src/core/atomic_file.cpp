#include "globe/core/atomic_file.h"

#include <unistd.h>
#include <atomic>
#include <fstream>
#include <system_error>

#include "globe/core/error.h"

namespace globe {

namespace fs = std::filesystem;

void write_file_atomically(const fs::path& path,
                           const std::function<void(const fs::path& temp)>& write) {
  static std::atomic<unsigned> counter{0};
  // Keep the extension last: format writers (stb, tinyexr) choose the format from it.
  fs::path temp = path.parent_path() / (".tmp-" + std::to_string(::getpid()) + "-" +
                                        std::to_string(counter++) + "-" + path.filename().string());
  try {
    write(temp);
  } catch (...) {
    std::error_code ec;
    fs::remove(temp, ec);
    throw;
  }
  std::error_code ec;
  fs::rename(temp, path, ec);
  if (ec) {
    fs::remove(temp, ec);
    throw_io_error(path.string() + ": cannot write (" + ec.message() + ")");
  }
}

void write_string_atomically(const fs::path& path, const std::string& contents) {
  write_file_atomically(path, [&](const fs::path& temp) {
    std::ofstream out(temp, std::ios::binary);
    if (!out) throw_io_error(path.string() + ": cannot open for writing");
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    out.close();
    if (!out) throw_io_error(path.string() + ": write failed (disk full?)");
  });
}

}  // namespace globe
