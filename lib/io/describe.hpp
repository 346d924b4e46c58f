// The report of fracfsi-info (in the spirit of gdalinfo / ncdump -h): mesh statistics, fields,
// operators, results and provenance of a fracfsi .h5 file, or mesh statistics of a .msh file.
#pragma once

#include <string>

namespace fracfsi {

std::string describe_file(const std::string& path);

}  // namespace fracfsi
