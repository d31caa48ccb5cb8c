#include "floorscan/core/error.h"
#include "floorscan/io/formats.h"

namespace floorscan::io::detail {

void refuse_e57(const std::string& path) {
    throw FormatError("io", path, "",
                      "E57 is not supported: no E57 decoder exists in Debian 12; "
                      "convert it first, e.g. with CloudCompare (save as PLY) or "
                      "`pdal translate in.e57 out.las`");
}

}  // namespace floorscan::io::detail
