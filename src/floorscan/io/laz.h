#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "floorscan/io/las_header.h"
#include "floorscan/io/laz_chunk.h"

// LAZ: LAS files whose point data LASzip compressed. The LASzip VLR (user "laszip encoded",
// record 22204) describes the point as a list of items and the chunking; the point data starts
// with the offset of the chunk table, which gives every chunk's byte size (and, for variable
// chunks, its point count). Chunks are independent, so they are decoded on all threads and
// delivered in file order.
namespace floorscan::io::detail {

// What the LASzip VLR says.
struct LaszipVlr {
    std::uint16_t compressor = 0;  // 2 pointwise chunked, 3 layered chunked
    std::uint8_t version_major = 0, version_minor = 0;
    std::uint16_t version_revision = 0;
    std::uint32_t chunk_size = 0;  // points per chunk; 0xFFFFFFFF: variable, in the chunk table
    laz::PointLayout layout;
    std::string describe() const;  // "LASzip 3.4r3, layered chunked (compressor 3), ..."
};

struct LazChunk {
    std::uint64_t offset = 0;  // file offset of the chunk
    std::uint64_t bytes = 0;
    std::uint32_t points = 0;
};

// Finds and checks the LASzip VLR against the header; refuses what this decoder does not handle
// (LASzip 1.x, wave packets, unknown items) with a FormatError naming what the file holds.
LaszipVlr parse_laszip_vlr(const std::string& path, const char* d, std::size_t size,
                           const LasHeader& header);

// Reads the chunk table and checks it against the file and the header's point count.
std::vector<LazChunk> read_chunk_table(const std::string& path, const char* d, std::size_t size,
                                       const LasHeader& header, const LaszipVlr& vlr);

// Decodes the points of a LAZ file into `builder`, in file order, on thread_count() threads.
void read_laz_points(const std::string& path, const char* d, std::size_t size,
                     const LasHeader& header, const ReadOptions& options, LasPointBuilder& builder,
                     FileInfo& info);

}  // namespace floorscan::io::detail
