#include "floorscan/depth/series.h"

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "floorscan/core/error.h"
#include "floorscan/depth/bag.h"
#include "floorscan/depth/file_bytes.h"

namespace floorscan::depth {

namespace fs = std::filesystem;

namespace {
std::vector<std::string> split(const std::string& s, char sep) {
    std::vector<std::string> out;
    std::string token;
    std::istringstream in(s);
    while (std::getline(in, token, sep)) out.push_back(token);
    if (!s.empty() && s.back() == sep) out.emplace_back();
    return out;
}

std::string trim(const std::string& s) {
    auto b = s.find_first_not_of(" \t\r\n\"");
    auto e = s.find_last_not_of(" \t\r\n\"");
    return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

std::optional<double> parse_number(const std::string& s) {
    double v = 0;
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || p != s.data() + s.size()) return std::nullopt;
    return v;
}

bool is_bag(const std::string& path) { return lower_extension(path) == ".bag"; }

struct ManifestRow {
    std::string file;
    double distance_mm = 0;
    std::string sensor;
    Intrinsics intrinsics;
};

std::vector<ManifestRow> read_manifest(const std::string& path) {
    std::string text = read_file_bytes(path);
    std::vector<ManifestRow> rows;
    std::string base = fs::path(path).parent_path().string();
    auto resolve = [&](const std::string& f) {
        return fs::path(f).is_absolute() || base.empty() ? f : (fs::path(base) / f).string();
    };
    if (lower_extension(path) == ".json") {
        nlohmann::json j;
        try {
            j = nlohmann::json::parse(text);
        } catch (const nlohmann::json::exception& e) {
            throw FormatError("depth", path, "", std::string("bad JSON manifest: ") + e.what());
        }
        const nlohmann::json& list = j.is_object() && j.contains("frames") ? j["frames"] : j;
        if (!list.is_array()) {
            throw FormatError("depth", path, "",
                              "manifest must be an array of frames or {\"frames\":[...]}");
        }
        std::size_t i = 0;
        for (const auto& e : list) {
            std::string where = "entry " + std::to_string(i++);
            if (!e.is_object() || !e.contains("file") || !e["file"].is_string() ||
                !e.contains("distance_mm") || !e["distance_mm"].is_number()) {
                throw FormatError("depth", path, where,
                                  "needs \"file\" and a numeric \"distance_mm\"");
            }
            ManifestRow r;
            r.file = resolve(e["file"].get<std::string>());
            r.distance_mm = e["distance_mm"].get<double>();
            if (e.contains("sensor") && e["sensor"].is_string()) r.sensor = e["sensor"];
            auto num = [&](const char* key, double* out) {
                if (e.contains(key) && e[key].is_number()) *out = e[key].get<double>();
            };
            num("fx", &r.intrinsics.fx);
            num("fy", &r.intrinsics.fy);
            num("cx", &r.intrinsics.cx);
            num("cy", &r.intrinsics.cy);
            num("baseline_mm", &r.intrinsics.baseline_mm);
            num("depth_scale", &r.intrinsics.depth_scale_mm);
            r.intrinsics.known = r.intrinsics.valid();
            rows.push_back(r);
        }
    } else {
        std::istringstream in(text);
        std::string line;
        std::vector<std::string> header;
        std::size_t line_no = 0;
        while (std::getline(in, line)) {
            ++line_no;
            if (trim(line).empty() || trim(line)[0] == '#') continue;
            auto cells = split(line, ',');
            for (auto& c : cells) c = trim(c);
            if (header.empty()) {
                header = cells;
                if (std::find(header.begin(), header.end(), "file") == header.end() ||
                    std::find(header.begin(), header.end(), "distance_mm") == header.end()) {
                    throw FormatError("depth", path, at_line(line_no),
                                      "manifest header needs the columns file and distance_mm");
                }
                continue;
            }
            ManifestRow r;
            r.intrinsics = Intrinsics{};
            for (std::size_t k = 0; k < header.size() && k < cells.size(); ++k) {
                const std::string& key = header[k];
                const std::string& v = cells[k];
                if (key == "file") {
                    r.file = resolve(v);
                } else if (key == "sensor") {
                    r.sensor = v;
                } else if (!v.empty()) {
                    auto n = parse_number(v);
                    if (!n) {
                        throw FormatError("depth", path, at_line(line_no),
                                          key + " is not a number: \"" + v + "\"");
                    }
                    if (key == "distance_mm") r.distance_mm = *n;
                    if (key == "fx") r.intrinsics.fx = *n;
                    if (key == "fy") r.intrinsics.fy = *n;
                    if (key == "cx") r.intrinsics.cx = *n;
                    if (key == "cy") r.intrinsics.cy = *n;
                    if (key == "baseline_mm") r.intrinsics.baseline_mm = *n;
                    if (key == "depth_scale") r.intrinsics.depth_scale_mm = *n;
                }
            }
            if (r.file.empty() || !(r.distance_mm > 0)) {
                throw FormatError("depth", path, at_line(line_no),
                                  "needs a file and a positive distance_mm");
            }
            r.intrinsics.known = r.intrinsics.valid();
            rows.push_back(r);
        }
    }
    for (const auto& r : rows) {
        if (!(r.distance_mm > 0)) {
            throw FormatError("depth", path, r.file, "distance_mm must be positive");
        }
    }
    if (rows.empty()) throw InputError("depth", path, "", "the manifest lists no frames");
    return rows;
}

std::string sensor_from_name(const std::string& path) {
    auto tokens = split(fs::path(path).stem().string(), '_');
    bool named = tokens.size() >= 2 && !tokens[0].empty() && distance_from_name(path);
    return named ? tokens[0] : "sensor";
}
}  // namespace

void InputOptions::validate() const {
    read.validate();
    if (distance_mm < 0) throw UsageError("depth", "", "", "the distance must be positive");
}

std::optional<double> distance_from_name(const std::string& path) {
    auto tokens = split(fs::path(path).stem().string(), '_');
    if (tokens.size() < 2) return std::nullopt;
    auto v = parse_number(tokens[1]);
    if (!v || !(*v > 0)) return std::nullopt;
    return v;
}

std::vector<SeriesSpec> discover_series(const std::string& input, const InputOptions& options) {
    options.validate();
    std::error_code ec;
    if (!fs::exists(input, ec)) throw InputError("depth", input, "", "no such file or folder");
    std::string manifest = options.manifest;
    bool is_dir = fs::is_directory(input, ec);
    if (manifest.empty() && is_dir) {
        for (const char* name : {"manifest.json", "manifest.csv"}) {
            if (fs::exists(fs::path(input) / name)) {
                manifest = (fs::path(input) / name).string();
                break;
            }
        }
    }
    if (manifest.empty() && !is_dir) {
        std::string ext = lower_extension(input);
        std::string stem = fs::path(input).stem().string();
        if ((ext == ".json" || ext == ".csv") && stem.rfind("manifest", 0) == 0) manifest = input;
    }
    std::map<std::pair<std::string, double>, SeriesSpec> groups;
    auto add = [&](const std::string& file, double distance, std::string sensor,
                   const std::optional<Intrinsics>& intr) {
        if (!options.sensor.empty()) sensor = options.sensor;
        auto& spec = groups[{sensor, distance}];
        spec.distance_mm = distance;
        spec.sensor = sensor;
        spec.files.push_back(file);
        spec.file_scales.push_back(intr ? intr->depth_scale_mm : 1.0);
        if (intr && intr->known) spec.intrinsics = intr;
    };
    if (!manifest.empty()) {
        for (const auto& r : read_manifest(manifest)) {
            if (!(r.intrinsics.depth_scale_mm > 0)) {
                throw FormatError("depth", manifest, r.file, "depth_scale must be positive");
            }
            add(r.file, r.distance_mm, r.sensor.empty() ? "sensor" : r.sensor, r.intrinsics);
        }
    } else {
        std::vector<std::string> files;
        if (is_dir) {
            for (const auto& e : fs::directory_iterator(input)) {
                if (!e.is_regular_file()) continue;
                std::string p = e.path().string();
                if (is_frame_file(p) || is_bag(p)) files.push_back(p);
            }
        } else {
            files.push_back(input);
        }
        std::sort(files.begin(), files.end());
        if (files.empty()) {
            throw InputError("depth", input, "",
                             "no depth frames (csv, tsv, txt, png, npy, pgm, bag)");
        }
        for (const auto& f : files) {
            auto d = distance_from_name(f);
            double distance = options.distance_mm > 0 ? options.distance_mm : d.value_or(0);
            if (!(distance > 0)) {
                throw UsageError("depth", f, "",
                                 "no distance: name frames <sensor>_<distance mm>_<n>.<ext>, "
                                 "give a manifest, or pass --distance");
            }
            add(f, distance, sensor_from_name(f), std::nullopt);
        }
    }
    std::vector<SeriesSpec> out;
    for (auto& [key, spec] : groups) out.push_back(std::move(spec));
    return out;
}

void for_each_frame(SeriesSpec& spec, const InputOptions& options,
                    const std::function<void(const DepthFrame&)>& consume) {
    int width = 0, height = 0;
    std::string first;
    std::size_t count = 0;
    auto check = [&](const DepthFrame& frame) {
        if (count == 0) {
            width = frame.width;
            height = frame.height;
            first = frame.source;
        } else if (frame.width != width || frame.height != height) {
            throw InputError("depth", frame.source, "",
                             "mixed resolutions: " + std::to_string(frame.width) + "x" +
                                 std::to_string(frame.height) + ", but " + first + " is " +
                                 std::to_string(width) + "x" + std::to_string(height));
        }
        require_valid_pixels(frame);
        ++count;
        consume(frame);
    };
    for (std::size_t fi = 0; fi < spec.files.size(); ++fi) {
        const std::string& file = spec.files[fi];
        if (options.max_frames && count >= options.max_frames) break;
        if (is_bag(file)) {
            BagRecording rec = read_bag(file, options.max_frames ? options.max_frames - count : 0);
            if (!spec.intrinsics && rec.intrinsics.known) spec.intrinsics = rec.intrinsics;
            if (spec.sensor == "sensor" && !rec.device.empty() && options.sensor.empty()) {
                spec.sensor = rec.device;
            }
            for (const auto& frame : rec.frames) check(frame);
        } else {
            DepthFrame frame = read_frame(file, options.read);
            double scale = fi < spec.file_scales.size() ? spec.file_scales[fi] : 1.0;
            if (scale != 1.0) {
                for (float& v : frame.mm) v = static_cast<float>(v * scale);
            }
            check(frame);
        }
    }
    if (count == 0)
        throw InputError("depth", spec.files.empty() ? "" : spec.files[0], "", "no frames");
}

}  // namespace floorscan::depth
