#pragma once
// The XML documents src/sim reads and edits (robot models, URDF, the scene), with tinyxml2, which
// stays private to the sim module.

#include <tinyxml2.h>

#include <cstdio>
#include <initializer_list>
#include <string>

#include "wos/core/error.hpp"

namespace wos::sim {

// Parses `text` into `doc`; text that is not XML is an InputError naming `file` and `field`.
inline void parseXml(tinyxml2::XMLDocument& doc, const std::string& text, const std::string& file,
                     const std::string& field) {
  if (doc.Parse(text.c_str(), text.size()) != tinyxml2::XML_SUCCESS)
    throw InputError(file, field, std::string("not XML: ") + doc.ErrorStr());
}

// `doc` as XML text.
inline std::string printXml(const tinyxml2::XMLDocument& doc) {
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  return std::string(printer.CStr());
}

// An attribute's number, printed exactly (%.17g: it reads back as the same double).
inline std::string xmlNumber(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

// An attribute's list of numbers (MJCF's "x y z"), each printed as xmlNumber does.
template <typename Numbers>
std::string xmlNumbers(const Numbers& v) {
  std::string out;
  for (const double x : v) {
    if (!out.empty()) out += ' ';
    out += xmlNumber(x);
  }
  return out;
}

// The same for a braced list, e.g. xmlNumbers({-e, e}).
inline std::string xmlNumbers(std::initializer_list<double> v) {
  return xmlNumbers<std::initializer_list<double>>(v);
}

}  // namespace wos::sim
