#include "floorscan/depth/series.h"

#include <algorithm>
#include <cctype>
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

// Shell-style match of a file name against a pattern with * (any run) and ? (one character).
bool glob_match(const char* pattern, const char* name) {
    if (*pattern == '\0') return *name == '\0';
    if (*pattern == '*') {
        for (const char* n = name;; ++n) {
            if (glob_match(pattern + 1, n)) return true;
            if (*n == '\0') return false;
        }
    }
    if (*name == '\0') return false;
    return (*pattern == '?' || *pattern == *name) && glob_match(pattern + 1, name + 1);
}

struct ManifestRow {
    std::string file;
    double distance_mm = 0;
    std::string sensor;
    Intrinsics intrinsics;
};

std::string resolve(const std::string& base, const std::string& f) {
    return fs::path(f).is_absolute() || base.empty() ? f : (fs::path(base) / f).string();
}

std::vector<ManifestRow> read_manifest_json(const std::string& path, const std::string& text) {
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
    std::vector<ManifestRow> rows;
    std::size_t i = 0;
    for (const auto& e : list) {
        std::string where = "entry " + std::to_string(i++);
        if (!e.is_object() || !e.contains("file") || !e["file"].is_string() ||
            !e.contains("distance_mm") || !e["distance_mm"].is_number()) {
            throw FormatError("depth", path, where, "needs \"file\" and a numeric \"distance_mm\"");
        }
        ManifestRow r;
        r.file = e["file"].get<std::string>();
        r.distance_mm = e["distance_mm"].get<double>();
        if (!(r.distance_mm > 0))
            throw FormatError("depth", path, where, "distance_mm must be positive");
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
        if (!(r.intrinsics.depth_scale_mm > 0)) {
            throw FormatError("depth", path, where, "depth_scale must be positive");
        }
        r.intrinsics.known = r.intrinsics.valid();
        rows.push_back(r);
    }
    return rows;
}

// One data row of a CSV manifest under `header`.
ManifestRow manifest_csv_row(const std::vector<std::string>& header,
                             const std::vector<std::string>& cells, const std::string& path,
                             const std::string& where) {
    ManifestRow r;
    for (std::size_t k = 0; k < header.size() && k < cells.size(); ++k) {
        const std::string& key = header[k];
        const std::string& v = cells[k];
        if (key == "file") {
            r.file = v;
        } else if (key == "sensor") {
            r.sensor = v;
        } else if (!v.empty()) {
            auto n = parse_number(v);
            if (!n)
                throw FormatError("depth", path, where,
                                  std::string(key).append(" is not a number: \"").append(v) + '"');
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
        throw FormatError("depth", path, where, "needs a file and a positive distance_mm");
    }
    if (!(r.intrinsics.depth_scale_mm > 0)) {
        throw FormatError("depth", path, where, "depth_scale must be positive");
    }
    r.intrinsics.known = r.intrinsics.valid();
    return r;
}

std::vector<ManifestRow> read_manifest_csv(const std::string& path, const std::string& text) {
    std::istringstream in(text);
    std::string line;
    std::vector<std::string> header;
    std::vector<ManifestRow> rows;
    std::size_t line_no = 0;
    while (std::getline(in, line)) {
        ++line_no;
        if (trim(line).empty() || trim(line)[0] == '#') continue;
        auto cells = split(line, ',');
        for (auto& c : cells) c = trim(c);
        if (!header.empty()) {
            rows.push_back(manifest_csv_row(header, cells, path, at_line(line_no)));
            continue;
        }
        header = cells;
        if (std::find(header.begin(), header.end(), "file") == header.end() ||
            std::find(header.begin(), header.end(), "distance_mm") == header.end()) {
            throw FormatError("depth", path, at_line(line_no),
                              "the header needs the columns file and distance_mm");
        }
    }
    return rows;
}

// Rows of a manifest (JSON or CSV) or distances.csv, file names as written.
std::vector<ManifestRow> read_manifest(const std::string& path) {
    std::string text = read_file_bytes(path);
    auto rows = lower_extension(path) == ".json" ? read_manifest_json(path, text)
                                                 : read_manifest_csv(path, text);
    if (rows.empty()) throw InputError("depth", path, "", "lists no frames");
    return rows;
}

std::string sensor_from_name(const std::string& path) {
    auto tokens = split(fs::path(path).stem().string(), '_');
    return distance_from_name(path) ? tokens[0] : "sensor";
}

// The manifest to use: --manifest, else manifest.json / manifest.csv in the folder, else INPUT
// itself when it is named manifest*.json|csv.
std::string find_manifest(const std::string& input, bool is_dir, const InputOptions& options) {
    if (!options.manifest.empty()) return options.manifest;
    if (is_dir) {
        for (const char* name : {"manifest.json", "manifest.csv"}) {
            if (fs::exists(fs::path(input) / name)) return (fs::path(input) / name).string();
        }
        return "";
    }
    std::string ext = lower_extension(input);
    std::string stem = fs::path(input).stem().string();
    return (ext == ".json" || ext == ".csv") && stem.rfind("manifest", 0) == 0 ? input : "";
}

std::vector<std::string> frame_files(const std::string& input, bool is_dir) {
    std::vector<std::string> files;
    if (!is_dir) return {input};
    for (const auto& e : fs::directory_iterator(input)) {
        if (!e.is_regular_file()) continue;
        std::string p = e.path().string();
        std::string name = e.path().filename().string();
        if (name == "distances.csv" || name.rfind("manifest.", 0) == 0) continue;
        if (is_frame_file(p) || is_bag(p)) files.push_back(p);
    }
    std::sort(files.begin(), files.end());
    if (files.empty()) {
        throw InputError("depth", input, "", "no depth frames (csv, tsv, txt, png, npy, pgm, bag)");
    }
    return files;
}

class SeriesGroups {
public:
    explicit SeriesGroups(const InputOptions& options) : options_(options) {}
    void add(const std::string& file, double distance, std::string sensor,
             const std::optional<Intrinsics>& intr) {
        if (!options_.sensor.empty()) sensor = options_.sensor;
        if (sensor.empty()) sensor = "sensor";
        auto& spec = groups_[{sensor, distance}];
        spec.distance_mm = distance;
        spec.sensor = sensor;
        spec.files.push_back(file);
        spec.file_scales.push_back(intr ? intr->depth_scale_mm : 1.0);
        if (intr && intr->known) spec.intrinsics = intr;
    }
    std::vector<SeriesSpec> take() {
        std::vector<SeriesSpec> out;
        for (auto& [key, spec] : groups_) out.push_back(std::move(spec));
        return out;
    }

private:
    const InputOptions& options_;
    std::map<std::pair<std::string, double>, SeriesSpec> groups_;
};

// Distances of frame files from --distance, distances.csv or the file names, in that order.
void group_by_name(const std::string& input, bool is_dir, const InputOptions& options,
                   SeriesGroups& groups) {
    std::vector<ManifestRow> patterns;
    std::string table = is_dir ? (fs::path(input) / "distances.csv").string() : "";
    if (!table.empty() && fs::exists(table)) patterns = read_manifest(table);
    for (const auto& f : frame_files(input, is_dir)) {
        if (options.distance_mm > 0) {
            groups.add(f, options.distance_mm, sensor_from_name(f), std::nullopt);
            continue;
        }
        const std::string name = fs::path(f).filename().string();
        auto row = std::find_if(patterns.begin(), patterns.end(), [&](const ManifestRow& r) {
            return glob_match(r.file.c_str(), name.c_str());
        });
        if (row != patterns.end()) {
            std::optional<Intrinsics> intr;
            if (row->intrinsics.known || row->intrinsics.depth_scale_mm != 1.0)
                intr = row->intrinsics;
            groups.add(f, row->distance_mm, row->sensor.empty() ? sensor_from_name(f) : row->sensor,
                       intr);
            continue;
        }
        auto d = distance_from_name(f);
        if (!d) {
            throw InputError("depth", f, "",
                             std::string("no distance in the file name (") + distance_rule() + ")");
        }
        groups.add(f, *d, sensor_from_name(f), std::nullopt);
    }
}
}  // namespace

void InputOptions::validate() const {
    read.validate();
    if (distance_mm < 0) throw UsageError("depth", "", "", "the distance must be positive");
}

const char* distance_rule() {
    return "name frames <sensor>_<distance mm>[_<frame>].<ext>: the sensor token starts with a "
           "letter, the distance token has two or more digits and no leading zero, optionally a "
           "fraction and \"mm\" (kinect_1500_07.csv and d435_800mm.bag are 1500 and 800 mm; "
           "depth_005.csv, wall_5_01.csv and 1500_07.csv name no distance); or give distances.csv "
           "(file or pattern, distance_mm), a manifest, or --distance";
}

std::optional<double> distance_from_name(const std::string& path) {
    auto tokens = split(fs::path(path).stem().string(), '_');
    if (tokens.size() < 2 || tokens[0].empty() ||
        !std::isalpha(static_cast<unsigned char>(tokens[0][0]))) {
        return std::nullopt;
    }
    std::string t = tokens[1];
    if (t.size() > 2 && t.compare(t.size() - 2, 2, "mm") == 0) t.resize(t.size() - 2);
    std::size_t digits = 0;
    while (digits < t.size() && std::isdigit(static_cast<unsigned char>(t[digits]))) ++digits;
    if (digits < 2 || t[0] == '0') return std::nullopt;
    if (digits < t.size()) {
        bool fraction = t[digits] == '.' && digits + 1 < t.size() &&
                        std::all_of(t.begin() + digits + 1, t.end(),
                                    [](unsigned char c) { return std::isdigit(c); });
        if (!fraction) return std::nullopt;
    }
    return parse_number(t);
}

std::vector<SeriesSpec> discover_series(const std::string& input, const InputOptions& options) {
    options.validate();
    std::error_code ec;
    if (!fs::exists(input, ec)) throw InputError("depth", input, "", "no such file or folder");
    const bool is_dir = fs::is_directory(input, ec);
    const std::string manifest = find_manifest(input, is_dir, options);
    SeriesGroups groups(options);
    if (!manifest.empty()) {
        const std::string base = fs::path(manifest).parent_path().string();
        for (const auto& r : read_manifest(manifest)) {
            groups.add(resolve(base, r.file), r.distance_mm, r.sensor, r.intrinsics);
        }
    } else {
        group_by_name(input, is_dir, options, groups);
    }
    return groups.take();
}

void for_each_frame(SeriesSpec& spec, const InputOptions& options,
                    const std::function<void(const DepthFrame&)>& consume) {
    int width = 0, height = 0;
    std::string first;
    std::size_t count = 0;
    auto check = [&](DepthFrame& frame, double scale) {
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
        if (scale != 1.0) {
            for (float& v : frame.mm) v = static_cast<float>(v * scale);
        }
        snap_to_depth_unit(frame, frame.unit_mm * scale);
        ++count;
        consume(frame);
    };
    for (std::size_t fi = 0; fi < spec.files.size(); ++fi) {
        const std::string& file = spec.files[fi];
        if (options.max_frames && count >= options.max_frames) break;
        const double scale = fi < spec.file_scales.size() ? spec.file_scales[fi] : 1.0;
        if (is_bag(file)) {
            BagRecording rec = read_bag(file, options.max_frames ? options.max_frames - count : 0);
            if (!spec.intrinsics && rec.intrinsics.known) spec.intrinsics = rec.intrinsics;
            if (spec.sensor == "sensor" && !rec.device.empty() && options.sensor.empty()) {
                spec.sensor = rec.device;
            }
            for (auto& frame : rec.frames) check(frame, scale);
        } else {
            DepthFrame frame = read_frame(file, options.read);
            check(frame, scale);
        }
    }
    if (count == 0) {
        throw InputError("depth", spec.files.empty() ? "" : spec.files[0], "", "no frames");
    }
}

}  // namespace floorscan::depth
