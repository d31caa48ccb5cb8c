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
void read_e57(const std::string& path, PointSink& sink, const ReadOptions& options, FileInfo& info);
// read_las also decodes LASzip-compressed point data (LAZ, laz.h).

}  // namespace floorscan::io::detail
