#pragma once
/// @file data_directory.hpp
/// Where wos finds its bundled data (scenarios, planner parameter sets, robots, stored plans),
/// never from the working directory: $WOS_DATA_DIR if set; else PREFIX/share/wos for a `wos`
/// installed as PREFIX/bin/wos; else the data/ folder of the source tree the build came from.

#include <string>

namespace wos {

/// The data folder (see the file comment); it may not exist (errors name it then).
std::string dataDirectory();

/// A bundled file: `nameOrPath` itself if it names an existing file (a pipe such as
/// /dev/fd/63 too), else dataDirectory()/SUBDIR/NAME.yaml (also when a folder of that name
/// exists: a run directory named `rod` does not hide the bundled Rod). Throws InputError (naming
/// `field` and every place looked in) if neither exists, or if `nameOrPath` is only a folder.
std::string resolveDataFile(const std::string& nameOrPath, const std::string& subdir,
                            const std::string& field, const std::string& what);

}  // namespace wos
