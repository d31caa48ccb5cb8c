#include "floorscan/core/error.h"
#include "floorscan/io/formats.h"

namespace floorscan::io::detail {

void read_pcd(const std::string& path, PointSink&, const ReadOptions&, FileInfo&) {
    throw FormatError("io", path, "", "the pcd reader is not built yet");
}

}  // namespace floorscan::io::detail
