#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "floorscan/io/reader.h"

// The LAS public header block and the conversion of LAS point records into PointSink chunks,
// shared by the uncompressed reader (las.cpp) and the LAZ decoder (laz.cpp).
namespace floorscan::io::detail {

struct LasHeader {
    int minor = 0;                // LAS 1.<minor>
    int format = 0;               // point data format 0-10 (compression bits removed)
    bool compressed = false;      // LASzip: bit 7 (or, in old writers, 6) of the format byte
    std::size_t header_size = 0;  // bytes of the public header block
    std::size_t data_offset = 0;  // offset to the point data
    std::size_t record_length = 0;
    std::uint32_t vlr_count = 0;
    std::uint64_t count = 0;  // points, legacy or LAS 1.4 count
    Vec3d scale = Vec3d::Ones();
    Vec3d offset = Vec3d::Zero();
};

// Parses and checks the header of the LAS file `path` mapped at `d` (`size` bytes); throws
// FormatError naming the field's byte offset. The point count is checked against the file size
// only for uncompressed data.
LasHeader parse_las_header(const std::string& path, const char* d, std::size_t size);

// Offset of the red channel in a point record of `format`, or 0 when it has no colour.
std::size_t las_rgb_offset(int format);

// Points in LAS record layout: x y z as int32 at bytes 0, 4, 8, the intensity at 12 and, when
// rgb_offset is not 0, red green blue as uint16 from rgb_offset.
struct RecordBlock {
    const char* data = nullptr;
    std::size_t count = 0;
    std::size_t stride = 0;
    std::size_t rgb_offset = 0;
};

// Scales and offsets records into float positions about a rounded origin and delivers them to a
// sink in chunks of options.chunk_points. Colours are 16-bit by the specification, but many
// writers store 8-bit values: the first 100,000 points decide, so blocks are held back until
// that many have arrived.
class LasPointBuilder {
public:
    LasPointBuilder(const LasHeader& header, const ReadOptions& options, PointSink& sink,
                    FileInfo& info);
    void add(const RecordBlock& block);
    // Delivers what is held back; throws InputError when the file held no points.
    void finish();

private:
    void convert(const RecordBlock& block);
    void decide_colour_depth(const RecordBlock& block);
    void release_held();
    void flush_chunk();

    const LasHeader& header_;
    const ReadOptions& options_;
    PointSink& sink_;
    FileInfo& info_;
    bool started_ = false;
    bool colours_ = false;
    bool depth_known_ = false;
    bool sixteen_bit_ = false;
    Vec3d shift_ = Vec3d::Zero();
    PointCloud chunk_;
    std::vector<char> held_;  // records held back until the colour depth is known
    RecordBlock held_layout_;
};

}  // namespace floorscan::io::detail
