#pragma once
/// @file error.hpp
/// The error type of wos: every user-facing failure names where it comes from (file, field, value).

#include <stdexcept>
#include <string>

namespace wos {

/// An input error: bad file, field or value. The message reads "FILE: FIELD: PROBLEM (got VALUE)".
class InputError : public std::runtime_error {
 public:
  /// Builds the message from its parts; any part may be empty.
  InputError(std::string file, std::string field, std::string problem, std::string value = {});

  /// The file (or other source) the bad input came from.
  const std::string& file() const { return file_; }
  /// The dotted path of the offending field, e.g. "patches[3].size".
  const std::string& field() const { return field_; }
  /// The offending value as text (may be empty).
  const std::string& value() const { return value_; }

 private:
  std::string file_, field_, value_;
};

}  // namespace wos
