#include "wos/core/error.hpp"

namespace wos {
namespace {
std::string compose(const std::string& file, const std::string& field, const std::string& problem,
                    const std::string& value) {
  std::string msg;
  if (!file.empty()) msg += file + ": ";
  if (!field.empty()) msg += field + ": ";
  msg += problem;
  if (!value.empty()) msg += " (got " + value + ")";
  return msg;
}
}  // namespace

InputError::InputError(std::string file, std::string field, std::string problem, std::string value)
    : std::runtime_error(compose(file, field, problem, value)),
      file_(std::move(file)),
      field_(std::move(field)),
      value_(std::move(value)) {}

}  // namespace wos
