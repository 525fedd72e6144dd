#pragma once
// The XML documents src/sim reads and edits (robot models, URDF, the scene), with tinyxml2, which
// stays private to the sim module.

#include <tinyxml2.h>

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

}  // namespace wos::sim
