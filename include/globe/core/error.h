// globe's single exception type. Library code throws globe::Error with a message a user can act
// on ("bunny.obj: 3 boundary loops (12, 40, 7 edges); fill holes or pass --holes"); the CLI prints
// what() as one line on stderr and exits non-zero. Non-convergence is reported in Result structs,
// never thrown.
#pragma once

#include <stdexcept>
#include <string>

namespace globe {

enum class ErrorKind {
  InvalidInput,    ///< the input cannot be processed as given (topology, bad values, bad options)
  IoError,         ///< a file could not be read, parsed or written
  NumericalError,  ///< an internal numerical failure (never expected; report it)
};

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  ErrorKind kind() const noexcept { return kind_; }

 private:
  ErrorKind kind_;
};

[[noreturn]] inline void throw_invalid_input(const std::string& message) {
  throw Error(ErrorKind::InvalidInput, message);
}
[[noreturn]] inline void throw_io_error(const std::string& message) {
  throw Error(ErrorKind::IoError, message);
}
[[noreturn]] inline void throw_numerical_error(const std::string& message) {
  throw Error(ErrorKind::NumericalError, message);
}

}  // namespace globe
