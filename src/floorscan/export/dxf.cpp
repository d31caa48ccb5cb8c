#include "floorscan/export/dxf.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>
#include <sstream>

#include "floorscan/core/atomic_file.h"
#include "floorscan/core/error.h"
#include "floorscan/core/log.h"
#include "floorscan/core/version.h"
#include "floorscan/model/wall_outline.h"

namespace floorscan::exporter {

namespace {

using model::distance_to_segment;
using model::point_in_polygon;

using model::Vec2;

constexpr double kPi = 3.14159265358979323846;
constexpr double kTickM = 0.06;
using model::kStraightOnSine;
using model::kWallJunctionToleranceM;

struct Layer {
    const char* name;
    int colour;  // AutoCAD Colour Index
};
// ACI 7 is black on a white sheet, white on a dark one.
constexpr Layer kLayers[] = {{"WALLS", 7}, {"DOORS", 30},     {"WINDOWS", 4},
                             {"ROOMS", 8}, {"DIMENSIONS", 5}, {"TEXT", 7}};

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

using model::drawable;

std::string number(double v) {
    if (!std::isfinite(v)) v = 0;
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.6f", v);
    std::string s = buf;
    if (s == "-0.000000") s = "0.000000";
    return s;
}

// DXF R12 text is in the drawing's code page; anything outside ASCII goes as \U+XXXX, which
// AutoCAD and LibreCAD decode in every version. Bytes that are not valid UTF-8 become '?'.
std::string dxf_text(const std::string& utf8) {
    std::string out;
    for (std::size_t i = 0; i < utf8.size();) {
        unsigned char c = utf8[i];
        unsigned code = 0;
        std::size_t len = 1;
        if (c < 0x80) {
            out += (c < 0x20) ? ' ' : static_cast<char>(c);
            ++i;
            continue;
        } else if ((c & 0xE0) == 0xC0) {
            code = c & 0x1F, len = 2;
        } else if ((c & 0xF0) == 0xE0) {
            code = c & 0x0F, len = 3;
        } else if ((c & 0xF8) == 0xF0) {
            code = c & 0x07, len = 4;
        } else {
            out += '?';
            ++i;
            continue;
        }
        bool ok = i + len <= utf8.size();
        for (std::size_t k = 1; ok && k < len; ++k) {
            unsigned char cc = utf8[i + k];
            ok = (cc & 0xC0) == 0x80;
            code = (code << 6) | (cc & 0x3F);
        }
        if (!ok || code > 0xFFFF) {
            out += '?';
            i += ok ? len : 1;
            continue;
        }
        char buf[16];
        std::snprintf(buf, sizeof buf, "\\U+%04X", code);
        out += buf;
        i += len;
    }
    return out;
}

std::string format_length(double metres, const std::string& units) {
    char buf[40];
    if (units == "cm") {
        std::snprintf(buf, sizeof buf, "%.0f", metres * 100);
    } else {
        std::snprintf(buf, sizeof buf, "%.2f", metres);
    }
    std::string s = buf;
    if (s == "-0" || s == "-0.00") s.erase(0, 1);
    return s;
}

// A generous width for `chars` characters of a CAD font (LibreCAD's stroke fonts and AutoCAD's
// txt run to about 0.8 of the height per character).
double text_width(std::size_t chars, double height) {
    return 0.8 * height * static_cast<double>(chars);
}

double readable_degrees(const Vec2& direction) {
    double a = std::atan2(direction.y(), direction.x()) * 180 / kPi;
    if (a > 90 + 1e-9) a -= 180;
    if (a <= -90 + 1e-9) a += 180;
    return a;
}

// The interior point farthest from the boundary on a fine grid: room labels go there, which for
// an L is in one of its arms rather than at the centroid near the inner corner.
Vec2 visual_centre(const std::vector<Vec2>& polygon) {
    Vec2 lo = polygon[0], hi = polygon[0];
    for (const auto& p : polygon) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    Vec2 middle = 0.5 * (lo + hi);
    double step = std::max(1e-3, (hi - lo).minCoeff() / 30);
    Vec2 best = middle;
    double best_score = -std::numeric_limits<double>::infinity();
    for (double y = lo.y() + step / 2; y < hi.y(); y += step) {
        for (double x = lo.x() + step / 2; x < hi.x(); x += step) {
            Vec2 p(x, y);
            if (!point_in_polygon(p, polygon)) continue;
            double clearance = std::numeric_limits<double>::infinity();
            for (std::size_t i = 0; i < polygon.size(); ++i) {
                clearance =
                    std::min(clearance,
                             distance_to_segment(p, polygon[i], polygon[(i + 1) % polygon.size()]));
            }
            double score = clearance - 0.05 * (p - middle).norm();
            if (score > best_score) best_score = score, best = p;
        }
    }
    return best;
}

class Entities {
public:
    explicit Entities(Vec2 offset) : offset_(std::move(offset)) {}
    void set_offset(const Vec2& offset) { offset_ = offset; }

    void line(const char* layer, const Vec2& a, const Vec2& b, const char* linetype = nullptr) {
        start("LINE", layer, linetype);
        point(10, a);
        point(11, b);
    }
    void polyline(const char* layer, const std::vector<Vec2>& points, bool closed,
                  const char* linetype = nullptr) {
        // R12 POLYLINE: header with the "vertices follow" flag, VERTEX entities, SEQEND.
        start("POLYLINE", layer, linetype);
        pair(66, "1");
        pair(10, number(0));
        pair(20, number(0));
        pair(30, number(0));
        pair(70, closed ? "1" : "0");
        for (const auto& p : points) {
            start("VERTEX", layer, linetype);
            point(10, p);
        }
        start("SEQEND", layer, nullptr);
    }
    // Counter-clockwise from start to end, in degrees (DXF ARC groups 50/51).
    void arc(const char* layer, const Vec2& centre, double radius, double start_deg,
             double end_deg) {
        start("ARC", layer, nullptr);
        point(10, centre);
        pair(40, number(radius));
        pair(50, number(start_deg));
        pair(51, number(end_deg));
        Vec2 r = Vec2::Constant(radius);
        extend(centre - r);
        extend(centre + r);
    }
    // Centred on `at` both ways (72 = 1 centre, 73 = 2 middle; the alignment point is 11/21).
    void text(const char* layer, const Vec2& at, double height, const std::string& text,
              double degrees = 0) {
        start("TEXT", layer, nullptr);
        point(10, at);
        pair(40, number(height));
        pair(1, dxf_text(text));
        if (degrees != 0) pair(50, number(degrees));
        pair(72, "1");
        point(11, at);
        pair(73, "2");
        ++texts_;
    }

    const std::string& str() const { return out_; }
    bool has_extent() const { return lo_.x() <= hi_.x(); }
    Vec2 lo() const { return lo_; }
    Vec2 hi() const { return hi_; }
    std::size_t texts() const { return texts_; }

private:
    void pair(int code, const std::string& value) {
        char buf[8];
        std::snprintf(buf, sizeof buf, "%3d\n", code);
        out_ += buf;
        out_ += value;
        out_ += '\n';
    }
    void start(const char* type, const char* layer, const char* linetype) {
        pair(0, type);
        pair(8, layer);
        if (linetype) pair(6, linetype);
    }
    void point(int code, const Vec2& p) {
        Vec2 q = p + offset_;
        pair(code, number(q.x()));
        pair(code + 10, number(q.y()));
        pair(code + 20, number(0));
        extend(p);
    }
    void extend(const Vec2& p) {
        Vec2 q = p + offset_;
        lo_ = lo_.cwiseMin(q);
        hi_ = hi_.cwiseMax(q);
    }

    Vec2 offset_;
    std::string out_;
    Vec2 lo_ = Vec2::Constant(std::numeric_limits<double>::infinity());
    Vec2 hi_ = Vec2::Constant(-std::numeric_limits<double>::infinity());
    std::size_t texts_ = 0;
};

struct PlanWall : model::WallOutline {
    // At an L corner the outline ends on the mitre: corners on the -n and the +n face.
    std::optional<std::pair<Vec2, Vec2>> mitre_a, mitre_b;
};

class LevelWriter {
public:
    LevelWriter(const model::Level& level, const DxfOptions& options, Entities& out)
        : level_(level), options_(options), out_(out) {}

    void run();
    static bool usable(const model::Room& room) {
        if (room.polygon.size() < 3) return false;
        for (const auto& p : room.polygon) {
            if (!drawable(p)) return false;
        }
        return true;
    }

private:
    bool inside_any_room(const Vec2& p) const {
        for (const auto* room : rooms_) {
            if (point_in_polygon(p, room->polygon)) return true;
        }
        return false;
    }
    bool faces_room(const PlanWall& w, double side) const {
        return model::wall_side_faces(w, side > 0 ? 1 : -1,
                                      [this](const Vec2& p) { return inside_any_room(p); });
    }
    void walls();
    std::optional<std::pair<Vec2, Vec2>> mitre(const PlanWall& w, bool at_start) const;
    void openings();
    void rooms();
    double clearance(const Vec2& at, const Vec2& along, double width) const;
    void dimension(const Vec2& a, const Vec2& b, Vec2 normal, double offset, bool may_flip);
    void dimensions();

    const model::Level& level_;
    const DxfOptions& options_;
    Entities& out_;
    std::vector<PlanWall> walls_;
    std::vector<model::OpeningOnWall> placed_;
    std::vector<const model::Room*> rooms_;
    std::vector<std::pair<Vec2, Vec2>> labels_;  // room label boxes (min, max corners)
    struct Value {
        Vec2 at, along;
        double width;
    };
    std::vector<Value> values_;  // dimension values placed so far
    std::size_t dropped_ = 0;
};

void LevelWriter::walls() {
    model::LevelOutlines outlines = model::wall_outlines(level_, options_.default_wall_thickness_m);
    dropped_ += outlines.dropped_walls + outlines.dropped_openings;
    for (std::size_t k : outlines.unplaced_openings) {
        log::warn(log::str("dxf: opening ", level_.openings[k].id, " is on no wall; not written"));
    }
    placed_ = std::move(outlines.openings);
    for (auto& outline : outlines.walls) {
        PlanWall w;
        static_cast<model::WallOutline&>(w) = std::move(outline);
        walls_.push_back(std::move(w));
    }
    for (auto& w : walls_) {
        w.mitre_a = mitre(w, true);
        w.mitre_b = mitre(w, false);
    }
}

// Where exactly two walls end at one point and turn by a clear angle, the two outlines meet on
// the mitre line (inner face with inner face, outer with outer) instead of overlapping in a
// corner square, so a CAD user sees one clean outline.
std::optional<std::pair<Vec2, Vec2>> LevelWriter::mitre(const PlanWall& w, bool at_start) const {
    Vec2 end = at_start ? w.a : w.b;
    Vec2 into = at_start ? w.u : Vec2(-w.u);
    const PlanWall* partner = nullptr;
    Vec2 partner_into = Vec2::Zero();
    for (const auto& other : walls_) {
        if (&other == &w) continue;
        double reach = other.thickness / 2 + kWallJunctionToleranceM;
        if (distance_to_segment(end, other.a, other.b) > reach) continue;
        bool starts = (other.a - end).norm() <= kWallJunctionToleranceM;
        bool ends = (other.b - end).norm() <= kWallJunctionToleranceM;
        if (partner || (!starts && !ends)) return std::nullopt;  // a tee or a crossing
        partner = &other;
        partner_into = starts ? other.u : Vec2(-other.u);
    }
    if (!partner || std::abs(cross(into, partner_into)) < kStraightOnSine) {
        return std::nullopt;  // a free end, or nearly straight on (under 15°)
    }
    auto intersect = [](const Vec2& p, const Vec2& d, const Vec2& q, const Vec2& e) {
        double det = d.x() * e.y() - d.y() * e.x();
        double t = ((q - p).x() * e.y() - (q - p).y() * e.x()) / det;
        return Vec2(p + t * d);
    };
    // The inner face of each wall is the one on the side of the other wall.
    double partner_inner = partner->n.dot(into) > 0 ? 1 : -1;
    auto corner = [&](double sign) {
        bool inner = (w.n * sign).dot(partner_into) > 0;
        double other_sign = inner ? partner_inner : -partner_inner;
        return intersect(end + w.n * (sign * w.thickness / 2), into,
                         end + partner->n * (other_sign * partner->thickness / 2), partner_into);
    };
    Vec2 minus = corner(-1), plus = corner(1);
    double limit = 3 * std::max(w.thickness, partner->thickness);
    if ((minus - end).norm() > limit || (plus - end).norm() > limit) return std::nullopt;
    return std::make_pair(minus, plus);
}

void LevelWriter::openings() {
    for (const auto& placed : placed_) {
        const model::Opening& opening = level_.openings[placed.opening];
        const PlanWall& w = walls_[placed.outline];
        const double s0 = placed.s0, s1 = placed.s1;
        Vec2 mid = w.a + w.u * (0.5 * (s0 + s1));
        double probe = w.thickness / 2 + 0.3;
        double side =
            inside_any_room(mid + w.n * probe) || !inside_any_room(mid - w.n * probe) ? 1 : -1;
        Vec2 h = w.n * (side * w.thickness / 2);
        Vec2 pa = w.a + w.u * s0, pb = w.a + w.u * s1;
        switch (opening.type) {
            case model::OpeningType::kDoor: {
                double width = s1 - s0;
                Vec2 hinge = pa + h;
                out_.line("DOORS", hinge, hinge + w.n * (side * width));
                double along = std::atan2(w.u.y(), w.u.x()) * 180 / kPi;
                // The leaf opens to n (side +1, 90° counter-clockwise of the wall direction) or
                // to -n; the swing runs counter-clockwise between the wall and the open leaf.
                if (side > 0) {
                    out_.arc("DOORS", hinge, width, along, along + 90);
                } else {
                    out_.arc("DOORS", hinge, width, along - 90, along);
                }
                break;
            }
            case model::OpeningType::kWindow:
                out_.line("WINDOWS", pa + h, pb + h);
                out_.line("WINDOWS", pa, pb);
                out_.line("WINDOWS", pa - h, pb - h);
                break;
            case model::OpeningType::kOpening:
                out_.line("DOORS", pa + h, pb + h, "DASHED");
                out_.line("DOORS", pa - h, pb - h, "DASHED");
                break;
        }
    }
    for (auto& w : walls_) {
        double cursor = -w.extend_a;
        auto emit = [&](double s0, double s1) {
            if (s1 - s0 < 1e-4) return;
            Vec2 p0 = w.a + w.u * s0, p1 = w.a + w.u * s1, h = w.n * (w.thickness / 2);
            std::pair<Vec2, Vec2> start{p0 - h, p0 + h}, end{p1 - h, p1 + h};
            if (w.mitre_a && s0 <= -w.extend_a + 1e-9) start = *w.mitre_a;
            if (w.mitre_b && s1 >= w.length + w.extend_b - 1e-9) end = *w.mitre_b;
            out_.polyline("WALLS", {start.first, end.first, end.second, start.second}, true,
                          w.assumed ? "DASHED" : nullptr);
        };
        for (const auto& gap : w.gaps) {
            emit(cursor, gap.first);
            cursor = std::max(cursor, gap.second);
        }
        emit(cursor, w.length + w.extend_b);
    }
}

void LevelWriter::rooms() {
    for (const auto& room : level_.rooms) {
        if (!usable(room)) {
            ++dropped_;
            continue;
        }
        out_.polyline("ROOMS", room.polygon, true);
        if (!options_.room_labels) continue;
        std::vector<std::string> lines;
        lines.push_back(room.name.empty() ? room.id : room.name);
        double area = room.area_m2 > 0 ? room.area_m2 : std::abs(model::polygon_area(room.polygon));
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.2f m\u00b2", area);
        lines.push_back(buf);
        std::string suffix = options_.units == "cm" ? " cm" : " m";
        if (room.width_m > 0 && room.length_m > 0) {
            lines.push_back(format_length(room.width_m, options_.units) + " \u00d7 " +
                            format_length(room.length_m, options_.units) + suffix);
        }
        if (room.ceiling_height_m > 0) {
            lines.push_back("h " + format_length(room.ceiling_height_m, options_.units) + suffix);
        }
        Vec2 centre = visual_centre(room.polygon);
        double step = options_.text_height_m * 1.5;
        std::size_t widest = 0;
        for (const auto& line : lines) widest = std::max(widest, line.size());
        Vec2 half(0.5 * text_width(widest, options_.text_height_m * 1.2),
                  0.5 * step * static_cast<double>(lines.size()));
        labels_.push_back({centre - half, centre + half});
        for (std::size_t i = 0; i < lines.size(); ++i) {
            double y = centre.y() + step * ((lines.size() - 1) / 2.0 - i);
            out_.text("TEXT", Vec2(centre.x(), y), options_.text_height_m * (i == 0 ? 1.2 : 1.0),
                      lines[i]);
        }
    }
}

// How far a dimension value centred at `at` along `along` keeps from the room labels and the
// other values (negative when it covers one). The value is taken as a row of discs as tall as
// the text; CAD users move texts freely, so a rough test is enough to avoid the worst.
double LevelWriter::clearance(const Vec2& at, const Vec2& along, double width) const {
    double radius = 0.6 * options_.dimension_text_height_m;
    double best = std::numeric_limits<double>::infinity();
    for (double t : {-0.5, -0.25, 0.0, 0.25, 0.5}) {
        Vec2 p = at + along * (t * width);
        for (const auto& box : labels_) {
            Vec2 nearest = p.cwiseMax(box.first).cwiseMin(box.second);
            best = std::min(best, (nearest - p).norm() - radius);
        }
        for (const auto& other : values_) {
            for (double k : {-0.5, -0.25, 0.0, 0.25, 0.5}) {
                Vec2 q = other.at + other.along * (k * other.width);
                best = std::min(best, (q - p).norm() - 2 * radius);
            }
        }
    }
    return best;
}

// Extension lines from the measured points, the dimension line at `offset` along `normal` (or
// farther out, or for interior walls on the other side, when its value would cover a label) with
// 45° ticks, and the value centred above it.
void LevelWriter::dimension(const Vec2& a, const Vec2& b, Vec2 normal, double offset,
                            bool may_flip) {
    Vec2 along = b - a;
    double length = along.norm();
    if (!(length > 1e-6)) return;
    along /= length;
    std::string value = format_length(length, options_.units);
    double width = text_width(value.size(), options_.dimension_text_height_m);
    double lift = options_.dimension_text_height_m * 0.9;
    double best = -std::numeric_limits<double>::infinity(), best_side = 1, best_offset = offset;
    for (double side : {1.0, -1.0}) {
        if (side < 0 && !may_flip) break;
        for (double rows : {0.0, 0.5, 1.0, 1.5}) {
            double o = offset + rows * options_.dimension_offset_m;
            double c = clearance(0.5 * (a + b) + normal * (side * (o + lift)), along, width);
            if (c > best + 1e-9) best = c, best_side = side, best_offset = o;
            if (c >= 0) break;
        }
        if (best >= 0) break;
    }
    normal *= best_side;
    offset = best_offset;
    Vec2 la = a + normal * offset, lb = b + normal * offset;
    double gap = 0.05, overshoot = 0.08;
    out_.line("DIMENSIONS", a + normal * gap, la + normal * overshoot);
    out_.line("DIMENSIONS", b + normal * gap, lb + normal * overshoot);
    out_.line("DIMENSIONS", la - along * overshoot, lb + along * overshoot);
    Vec2 tick = (along + normal).normalized() * kTickM;
    out_.line("DIMENSIONS", la - tick, la + tick);
    out_.line("DIMENSIONS", lb - tick, lb + tick);
    Vec2 at = 0.5 * (la + lb) + normal * lift;
    values_.push_back({at, along, width});
    out_.text("DIMENSIONS", at, options_.dimension_text_height_m, value, readable_degrees(along));
}

void LevelWriter::dimensions() {
    if (walls_.empty()) return;
    Vec2 lo = walls_[0].a, hi = walls_[0].a;
    double half_t = 0;
    const PlanWall* longest = &walls_[0];
    for (const auto& w : walls_) {
        lo = lo.cwiseMin(w.a).cwiseMin(w.b);
        hi = hi.cwiseMax(w.a).cwiseMax(w.b);
        half_t = std::max(half_t, w.thickness / 2);
        if (w.length > longest->length) longest = &w;
    }
    Vec2 centre = 0.5 * (lo + hi);
    for (const auto& w : walls_) {
        bool left = faces_room(w, 1), right = faces_room(w, -1);
        double side;
        if (left != right) {
            side = left ? -1 : 1;
        } else {
            side = (0.5 * (w.a + w.b) - centre).dot(w.n) >= 0 ? 1 : -1;
        }
        // Exterior walls keep their value outside; interior ones may use either room, starting
        // closer to the wall where the room's label is.
        bool interior = left && right;
        dimension(w.a, w.b, w.n * side,
                  w.thickness / 2 + options_.dimension_offset_m * (interior ? 0.5 : 1.0),
                  left == right);
    }
    // Overall extent along the building's axes (the longest wall's direction, folded into
    // [0°, 90°)), below and to the left of everything else.
    double theta = std::fmod(std::atan2(longest->u.y(), longest->u.x()) + 2 * kPi, kPi / 2);
    Vec2 uu(std::cos(theta), std::sin(theta)), vv(-uu.y(), uu.x());
    double u_lo = 1e300, u_hi = -1e300, v_lo = 1e300, v_hi = -1e300;
    for (const auto& w : walls_) {
        for (const Vec2& p : {w.a, w.b}) {
            u_lo = std::min(u_lo, p.dot(uu)), u_hi = std::max(u_hi, p.dot(uu));
            v_lo = std::min(v_lo, p.dot(vv)), v_hi = std::max(v_hi, p.dot(vv));
        }
    }
    double offset = half_t + 2.5 * options_.dimension_offset_m;
    if (u_hi - u_lo > 1e-3) {
        dimension(uu * u_lo + vv * v_lo, uu * u_hi + vv * v_lo, -vv, offset, false);
    }
    if (v_hi - v_lo > 1e-3) {
        dimension(uu * u_lo + vv * v_hi, uu * u_lo + vv * v_lo, -uu, offset, false);
    }
}

void LevelWriter::run() {
    for (const auto& room : level_.rooms) {
        if (usable(room)) rooms_.push_back(&room);
    }
    walls();
    openings();
    rooms();
    if (options_.dimensions) dimensions();
    if (dropped_ > 0) {
        log::warn(log::str(
            "dxf: level ", level_.name, ": ", dropped_,
            " walls, rooms or openings with non-finite or out-of-range coordinates left out"));
    }
}

// Extent in x and y of a level's finite geometry, for laying levels side by side.
bool level_extent(const model::Level& level, Vec2& lo, Vec2& hi) {
    lo = Vec2::Constant(std::numeric_limits<double>::infinity());
    hi = -lo;
    auto add = [&](const Vec2& p) {
        if (drawable(p)) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    };
    for (const auto& w : level.walls) {
        if (drawable(w.start) && drawable(w.end)) add(w.start), add(w.end);
    }
    for (const auto& r : level.rooms) {
        if (LevelWriter::usable(r)) {
            for (const auto& p : r.polygon) add(p);
        }
    }
    return lo.x() <= hi.x();
}

void header_var(std::ostringstream& out, const char* name) { out << "  9\n" << name << "\n"; }

void table_start(std::ostringstream& out, const char* name, int count) {
    out << "  0\nTABLE\n  2\n" << name << "\n 70\n" << count << "\n";
}

std::string document(const Entities& entities, const Vec2& site) {
    Vec2 lo = entities.has_extent() ? entities.lo() : Vec2(0, 0);
    Vec2 hi = entities.has_extent() ? entities.hi() : Vec2(1, 1);
    std::ostringstream out;
    out << "999\nfloorscan " << kVersion << " plan; drawing units are metres\n";
    // The offset that takes plan.json coordinates to these (the input's own, for a
    // georeferenced scan); 0 0 with --local or for a scan without one.
    out << "999\nsite offset " << number(site.x()) << " " << number(site.y()) << "\n";
    out << "  0\nSECTION\n  2\nHEADER\n";
    header_var(out, "$ACADVER");
    out << "  1\nAC1009\n";
    header_var(out, "$INSBASE");
    out << " 10\n0.0\n 20\n0.0\n 30\n0.0\n";
    header_var(out, "$EXTMIN");
    out << " 10\n" << number(lo.x()) << "\n 20\n" << number(lo.y()) << "\n 30\n0.0\n";
    header_var(out, "$EXTMAX");
    out << " 10\n" << number(hi.x()) << "\n 20\n" << number(hi.y()) << "\n 30\n0.0\n";
    header_var(out, "$LIMMIN");
    out << " 10\n" << number(lo.x()) << "\n 20\n" << number(lo.y()) << "\n";
    header_var(out, "$LIMMAX");
    out << " 10\n" << number(hi.x()) << "\n 20\n" << number(hi.y()) << "\n";
    header_var(out, "$LUNITS");  // 2 = decimal
    out << " 70\n2\n";
    header_var(out, "$LUPREC");
    out << " 70\n3\n";
    header_var(out, "$LTSCALE");
    out << " 40\n1.0\n";
    header_var(out, "$TEXTSTYLE");
    out << "  7\nSTANDARD\n";
    header_var(out, "$CLAYER");
    out << "  8\n0\n";
    out << "  0\nENDSEC\n";

    out << "  0\nSECTION\n  2\nTABLES\n";
    // LTYPE: 72 = 65 ('A' alignment), 73 = dash count, 40 = pattern length, 49 = dash lengths.
    table_start(out, "LTYPE", 2);
    out << "  0\nLTYPE\n  2\nCONTINUOUS\n 70\n0\n  3\nSolid line\n 72\n65\n 73\n0\n 40\n0.0\n";
    out << "  0\nLTYPE\n  2\nDASHED\n 70\n0\n  3\nDashed __ __ __\n 72\n65\n 73\n2\n"
           " 40\n0.15\n 49\n0.1\n 49\n-0.05\n";
    out << "  0\nENDTAB\n";
    table_start(out, "LAYER", 1 + static_cast<int>(std::size(kLayers)));
    out << "  0\nLAYER\n  2\n0\n 70\n0\n 62\n7\n  6\nCONTINUOUS\n";
    for (const auto& layer : kLayers) {
        out << "  0\nLAYER\n  2\n"
            << layer.name << "\n 70\n0\n 62\n"
            << layer.colour << "\n  6\nCONTINUOUS\n";
    }
    out << "  0\nENDTAB\n";
    table_start(out, "STYLE", 1);
    out << "  0\nSTYLE\n  2\nSTANDARD\n 70\n0\n 40\n0.0\n 41\n1.0\n 50\n0.0\n 71\n0\n"
           " 42\n0.2\n  3\ntxt\n  4\n\n";
    out << "  0\nENDTAB\n";
    out << "  0\nENDSEC\n";
    out << "  0\nSECTION\n  2\nBLOCKS\n  0\nENDSEC\n";
    out << "  0\nSECTION\n  2\nENTITIES\n" << entities.str() << "  0\nENDSEC\n";
    out << "  0\nEOF\n";
    return out.str();
}

void require(bool ok, const std::string& field, const std::string& what) {
    if (!ok) throw UsageError("dxf", "", "", "option " + field + " " + what);
}

bool positive_at_most(double v, double max) { return std::isfinite(v) && v > 0 && v <= max; }

}  // namespace

void DxfOptions::validate() const {
    require(units == "m" || units == "cm", "units",
            "must be \"m\" or \"cm\", not \"" + units + "\"");
    require(level >= -1, "level", "must be a level index or -1 for all");
    require(std::isfinite(level_spacing_m) && level_spacing_m >= 0 && level_spacing_m <= 1000,
            "level_spacing_m", "must be within 0-1000 m");
    require(positive_at_most(default_wall_thickness_m, 2), "default_wall_thickness_m",
            "must be within 0-2 m");
    require(positive_at_most(text_height_m, 10), "text_height_m", "must be within 0-10 m");
    require(positive_at_most(dimension_text_height_m, 10), "dimension_text_height_m",
            "must be within 0-10 m");
    require(positive_at_most(dimension_offset_m, 100), "dimension_offset_m",
            "must be within 0-100 m");
}

void write_dxf(const model::FloorPlan& plan, const std::string& path, const DxfOptions& options) {
    options.validate();
    if (options.level >= static_cast<int>(plan.levels.size()) && !plan.levels.empty()) {
        throw UsageError(
            "dxf", "", "",
            log::str("level ", options.level, " asked for, the plan has ", plan.levels.size()));
    }
    std::vector<const model::Level*> levels;
    for (std::size_t i = 0; i < plan.levels.size(); ++i) {
        if (options.level < 0 || static_cast<int>(i) == options.level) {
            levels.push_back(&plan.levels[i]);
        }
    }
    const Vec2 site =
        options.local ? Vec2(Vec2::Zero()) : Vec2(model::site_offset_m(plan.frame).head<2>());
    Entities entities(site);
    double next_x = 0;
    bool drew = false;
    for (const auto* level : levels) {
        Vec2 lo, hi;
        if (!level_extent(*level, lo, hi)) continue;
        // Levels side by side along x, each titled above its drawing.
        Vec2 offset = drew ? Vec2(next_x - lo.x(), site.y()) : site;
        entities.set_offset(offset);
        LevelWriter(*level, options, entities).run();
        double top = entities.has_extent() ? entities.hi().y() : hi.y();
        entities.text("TEXT", Vec2(0.5 * (lo.x() + hi.x()), top + 3 * options.text_height_m),
                      options.text_height_m * 2, level->name.empty() ? "Level" : level->name);
        next_x = entities.hi().x() + options.level_spacing_m;
        drew = true;
    }
    if (!drew) {
        entities.set_offset(site);
        entities.text("TEXT", Vec2(0, 0), options.text_height_m * 2,
                      "floorscan: no walls or rooms to draw");
        log::warn("dxf: the plan has no walls or rooms; plan.dxf holds only a note");
    }
    AtomicFile file(path);
    file.stream() << document(entities, site);
    file.commit();
}

}  // namespace floorscan::exporter
