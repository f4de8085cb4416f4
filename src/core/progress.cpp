#include "globe/core/progress.h"

#include "globe/core/error.h"

namespace globe {

void report_progress(const Progress& progress, std::string_view stage, double fraction) {
  if (progress && !progress(stage, fraction)) {
    throw Error(ErrorKind::InvalidInput, std::string("cancelled during ") + std::string(stage));
  }
}

}  // namespace globe
