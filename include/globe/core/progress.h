// Progress reporting: long algorithms take an optional Progress callback and call it with a stage
// name and the fraction done in [0, 1]. Returning false cancels the algorithm (it then throws
// globe::Error "cancelled"). The library never prints; the CLI turns these calls into a progress
// line on stderr (stage, percent, elapsed, ETA).
#pragma once

#include <functional>
#include <string_view>

namespace globe {

using Progress = std::function<bool(std::string_view stage, double fraction)>;

/// Calls `progress` if it is set; throws globe::Error(InvalidInput, "cancelled") when it returns
/// false.
void report_progress(const Progress& progress, std::string_view stage, double fraction);

}  // namespace globe
