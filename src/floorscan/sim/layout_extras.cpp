#include <cmath>

#include "floorscan/core/error.h"
#include "floorscan/core/geometry.h"
#include "floorscan/sim/layout_reader.h"

namespace floorscan::sim {

namespace {
constexpr double kPi = 3.14159265358979323846;
nlohmann::json pt(const Vec2& p) { return nlohmann::json::array({p.x(), p.y()}); }
}  // namespace

std::vector<Vec2> LayoutStair::footprint() const {
    double a = direction_deg * kPi / 180.0;
    Vec2 d(std::cos(a), std::sin(a));
    Vec2 n(-d.y(), d.x());
    double h = width / 2;
    return {start - h * n, start + length * d - h * n, start + length * d + h * n, start + h * n};
}

namespace layout_json {

std::string index_path(const std::string& base, const char* key, std::size_t i) {
    return (base.empty() ? std::string(key) : base + "." + key) + "[" + std::to_string(i) + "]";
}

LayoutCeiling read_ceiling(const Reader& r) {
    LayoutCeiling c;
    if (r.has("height")) {
        r.only({"height"});
        c.low = c.high = r.positive("height", 2.5);
        return c;
    }
    r.only({"low", "high", "rise_direction_deg", "shape", "cap"});
    c.low = r.positive("low", 2.5);
    c.high = r.positive("high", c.low);
    c.rise_direction_deg = r.number("rise_direction_deg", 0);
    if (c.high < c.low) r.fail("\"high\" must not be below \"low\"", "high");
    std::string shape = r.text("shape", "slope");
    if (shape != "slope" && shape != "gable") r.fail("expected \"slope\" or \"gable\"", "shape");
    c.gable = shape == "gable";
    if (r.has("cap")) {
        c.cap = r.positive("cap", c.high);
        if (*c.cap <= c.low || *c.cap > c.high)
            r.fail("must lie above \"low\" and not above \"high\"", "cap");
    }
    return c;
}

json ceiling_json(const LayoutCeiling& c) {
    if (!c.sloped()) return {{"height", c.low}};
    json j = {{"low", c.low}, {"high", c.high}, {"rise_direction_deg", c.rise_direction_deg}};
    if (c.gable) j["shape"] = "gable";
    if (c.cap) j["cap"] = *c.cap;
    return j;
}

void read_level_extras(const Reader& r, LayoutLevel& level) {
    const json& stairs = r.array("stairs");
    for (std::size_t i = 0; i < stairs.size(); ++i) {
        Reader s(stairs[i], r.source(), index_path(r.path(), "stairs", i));
        s.only({"id", "start", "direction_deg", "width", "length", "steps", "rise"});
        LayoutStair st;
        st.id = s.text("id", "s" + std::to_string(i));
        st.start = s.point("start");
        st.direction_deg = s.number("direction_deg", 0);
        st.width = s.positive("width", 1.0);
        st.length = s.positive("length", 3.0);
        double steps = s.number("steps", 14);
        if (steps != std::floor(steps) || steps < 2 || steps > 40)
            s.fail("expected a whole number from 2 to 40", "steps");
        st.steps = static_cast<int>(steps);
        if (s.has("rise")) st.rise = s.positive("rise", 3.0);
        level.stairs.push_back(st);
    }
    const json& voids = r.array("voids");
    for (std::size_t i = 0; i < voids.size(); ++i) {
        std::string where = index_path(r.path(), "voids", i);
        if (!voids[i].is_array()) throw FormatError("sim", r.source(), where, "expected points");
        std::vector<Vec2> poly;
        for (std::size_t k = 0; k < voids[i].size(); ++k)
            poly.push_back(r.point_at(voids[i][k], where + "[" + std::to_string(k) + "]"));
        level.voids.push_back(poly);
    }
}

void level_extras_json(const LayoutLevel& level, json& out) {
    if (!level.stairs.empty()) {
        json stairs = json::array();
        for (const auto& st : level.stairs) {
            json j = {{"id", st.id},         {"start", pt(st.start)},
                      {"width", st.width},   {"direction_deg", st.direction_deg},
                      {"length", st.length}, {"steps", st.steps}};
            if (st.rise) j["rise"] = *st.rise;
            stairs.push_back(j);
        }
        out["stairs"] = stairs;
    }
    if (!level.voids.empty()) {
        json voids = json::array();
        for (const auto& v : level.voids) {
            json poly = json::array();
            for (const auto& p : v) poly.push_back(pt(p));
            voids.push_back(poly);
        }
        out["voids"] = voids;
    }
}

bool convex(const std::vector<Vec2>& poly) {
    if (poly.size() < 3) return false;
    int sign = 0;
    for (std::size_t i = 0, n = poly.size(); i < n; ++i) {
        double c =
            geometry::cross(poly[(i + 1) % n] - poly[i], poly[(i + 2) % n] - poly[(i + 1) % n]);
        if (std::abs(c) < 1e-12) continue;
        int s = c > 0 ? 1 : -1;
        if (sign != 0 && s != sign) return false;
        sign = s;
    }
    return sign != 0;
}

void validate_level_extras(const Layout& layout, std::size_t li, const std::string& source) {
    const LayoutLevel& level = layout.levels[li];
    std::string where = "levels[" + std::to_string(li) + "]";
    for (std::size_t i = 0; i < level.stairs.size(); ++i) {
        const LayoutStair& st = level.stairs[i];
        std::string sw = index_path(where, "stairs", i);
        if (!st.rise && li + 1 >= layout.levels.size())
            throw FormatError("sim", source, sw + ".rise",
                              "the top level's stairs need a \"rise\" (no level above)");
        double rise = st.rise ? *st.rise : layout.levels[li + 1].floor_z - level.floor_z;
        if (rise / st.steps > 0.25 || st.length / st.steps < 0.15)
            throw FormatError("sim", source, sw,
                              "steps steeper than 25 cm risers or shallower than 15 cm treads");
    }
    for (std::size_t i = 0; i < level.voids.size(); ++i) {
        if (!convex(level.voids[i]))
            throw FormatError("sim", source, index_path(where, "voids", i),
                              "a void must be a convex polygon of at least 3 corners");
        if (li == 0)
            throw FormatError("sim", source, index_path(where, "voids", i),
                              "the ground level's floor has no slab to cut");
    }
}

}  // namespace layout_json
}  // namespace floorscan::sim
