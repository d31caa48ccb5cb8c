#pragma once

#include <string>

#include "floorscan/io/reader.h"

// One function per format; read_points() in reader.cpp dispatches to them. Each fills `info`
// (format, encoding, fields, counts) and streams points through `sink`.
namespace floorscan::io::detail {

void read_ply(const std::string& path, PointSink& sink, const ReadOptions& options, FileInfo& info);
void read_pcd(const std::string& path, PointSink& sink, const ReadOptions& options, FileInfo& info);
void read_obj(const std::string& path, PointSink& sink, const ReadOptions& options, FileInfo& info);
void read_xyz(const std::string& path, PointSink& sink, const ReadOptions& options, FileInfo& info);
void read_las(const std::string& path, PointSink& sink, const ReadOptions& options, FileInfo& info);
// LAS and LAZ: read_las decodes LASzip-compressed point data (laz.h).
// E57 is recognised and refused with a message naming a converter.
[[noreturn]] void refuse_e57(const std::string& path);

}  // namespace floorscan::io::detail
