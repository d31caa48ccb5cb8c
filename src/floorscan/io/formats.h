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
// glTF/GLB, FBX, STL, COLLADA and 3DS through Assimp; info.format says which (OBJ and PLY too,
// for bench/io's comparison with the own readers). `data_path` holds
// the bytes (a decompressed copy of a gzipped `path`); errors and external resources go by `path`.
void read_assimp(const std::string& path, const std::string& data_path, PointSink& sink,
                 const ReadOptions& options, FileInfo& info);

}  // namespace floorscan::io::detail
