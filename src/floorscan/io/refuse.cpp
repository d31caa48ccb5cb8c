#include "floorscan/core/error.h"
#include "floorscan/io/formats.h"

namespace floorscan::io::detail {

void refuse_laz(const std::string& path) {
    throw FormatError("io", path, "",
                      "LAZ (compressed LAS) is not supported: no LAZ decoder exists "
                      "in Debian 12; convert it first, e.g. `laszip -i in.laz -o out.las` or "
                      "`pdal translate in.laz out.las`");
}

}  // namespace floorscan::io::detail
