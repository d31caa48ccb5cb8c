#pragma once

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "floorscan/core/error.h"
#include "floorscan/sim/layout.h"

namespace floorscan::sim::layout_json {

using nlohmann::json;

// Reads fields of one JSON object and reports problems with the object's path.
class Reader {
public:
    Reader(const json& j, std::string source, std::string path)
        : j_(j), source_(std::move(source)), path_(std::move(path)) {
        if (!j_.is_object()) fail("expected an object");
    }

    [[noreturn]] void fail(const std::string& what, const std::string& key = "") const {
        throw FormatError("sim", source_, key.empty() ? path_ : sub(key), what);
    }
    std::string sub(const std::string& key) const {
        return path_.empty() ? key : path_ + "." + key;
    }
    bool has(const char* key) const { return j_.contains(key) && !j_.at(key).is_null(); }
    const json& at(const char* key) const {
        if (!has(key)) fail(std::string("missing field \"") + key + "\"");
        return j_.at(key);
    }

    double number(const char* key) const {
        const json& v = at(key);
        if (!v.is_number()) fail("expected a number", key);
        double d = v.get<double>();
        if (!std::isfinite(d)) fail("expected a finite number", key);
        return d;
    }
    double number(const char* key, double fallback) const {
        return has(key) ? number(key) : fallback;
    }
    double positive(const char* key, double fallback) const {
        double d = number(key, fallback);
        if (!(d > 0)) fail("must be greater than 0", key);
        return d;
    }
    std::string text(const char* key, const std::string& fallback) const {
        if (!has(key)) return fallback;
        if (!at(key).is_string()) fail("expected a string", key);
        return at(key).get<std::string>();
    }
    bool flag(const char* key, bool fallback) const {
        if (!has(key)) return fallback;
        if (!at(key).is_boolean()) fail("expected true or false", key);
        return at(key).get<bool>();
    }
    Vec2 point(const char* key) const { return point_at(at(key), sub(key)); }
    Vec2 point_at(const json& v, const std::string& where) const {
        if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number()) {
            throw FormatError("sim", source_, where, "expected a point [x, y]");
        }
        return {v[0].get<double>(), v[1].get<double>()};
    }
    std::vector<Vec2> points(const char* key) const {
        const json& v = at(key);
        if (!v.is_array()) fail("expected an array of points [x, y]", key);
        std::vector<Vec2> out;
        for (std::size_t i = 0; i < v.size(); ++i) {
            out.push_back(point_at(v[i], sub(key) + "[" + std::to_string(i) + "]"));
        }
        return out;
    }
    const json& array(const char* key) const {
        static const json empty = json::array();
        if (!has(key)) return empty;
        if (!at(key).is_array()) fail("expected an array", key);
        return at(key);
    }
    void only(std::initializer_list<const char*> keys) const {
        for (const auto& item : j_.items()) {
            const std::string& k = item.key();
            if (std::none_of(keys.begin(), keys.end(), [&](const char* s) { return k == s; })) {
                fail("unknown field \"" + k + "\"", k);
            }
        }
    }
    const std::string& path() const { return path_; }
    const std::string& source() const { return source_; }

private:
    const json& j_;
    std::string source_;
    std::string path_;
};

std::string index_path(const std::string& base, const char* key, std::size_t i);

// The parts of the layout schema beyond walls, rooms, openings and furniture
// (layout_extras.cpp).
LayoutCeiling read_ceiling(const Reader& r);
json ceiling_json(const LayoutCeiling& c);
// "stairs" and "voids" of a level.
void read_level_extras(const Reader& r, LayoutLevel& level);
void level_extras_json(const LayoutLevel& level, json& out);
void validate_level_extras(const Layout& layout, std::size_t li, const std::string& source);

}  // namespace floorscan::sim::layout_json
