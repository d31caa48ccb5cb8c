#include "floorscan/export/dxf.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>

#include "floorscan/core/error.h"
#include "floorscan/model/drawing_frame.h"
#include "support/sample_plans.h"
#include "support/test_support.h"

namespace floorscan::exporter {
namespace {

using model::Vec2;
using testing::read_text;
using testing::temp_dir;

struct Pair {
    int code;
    std::string value;
};

// One entity or table entry: its type (group 0) and the groups up to the next 0.
struct Record {
    std::string type;
    std::vector<Pair> groups;
    std::string get(int code, const std::string& fallback = "") const {
        for (const auto& g : groups) {
            if (g.code == code) return g.value;
        }
        return fallback;
    }
    double num(int code) const { return std::stod(get(code, "nan")); }
    Vec2 point(int code) const { return Vec2(num(code), num(code + 10)); }
};

struct Polyline {
    std::string layer, linetype;
    bool closed = false;
    std::vector<Vec2> vertices;
};

// A DXF read back group by group (code line, value line), split into its sections.
struct Dxf {
    std::vector<Pair> pairs;
    std::map<std::string, std::vector<Record>> sections;  // HEADER holds one record per variable
    std::vector<Record> entities;                         // POLYLINE/VERTEX/SEQEND kept as read
    std::vector<Polyline> polylines;
    std::map<std::string, int> layer_colours;
    std::vector<std::string> linetypes;

    std::vector<const Record*> of(const std::string& type, const std::string& layer) const {
        std::vector<const Record*> out;
        for (const auto& e : entities) {
            if (e.type == type && e.get(8) == layer) out.push_back(&e);
        }
        return out;
    }
    std::vector<std::string> texts(const std::string& layer) const {
        std::vector<std::string> out;
        for (const auto* e : of("TEXT", layer)) out.push_back(e->get(1));
        return out;
    }
    std::vector<Polyline> polylines_on(const std::string& layer) const {
        std::vector<Polyline> out;
        for (const auto& p : polylines) {
            if (p.layer == layer) out.push_back(p);
        }
        return out;
    }
    std::string header(const std::string& name, int code) const {
        for (const auto& r : sections.at("HEADER")) {
            if (r.type == name) return r.get(code);
        }
        return "";
    }
};

std::string trim(std::string s) {
    while (!s.empty() && (s.back() == '\r' || s.back() == ' ')) s.pop_back();
    std::size_t start = s.find_first_not_of(' ');
    return start == std::string::npos ? "" : s.substr(start);
}

Dxf parse(const std::string& text) {
    Dxf dxf;
    std::istringstream in(text);
    std::string code, value;
    while (std::getline(in, code)) {
        if (!std::getline(in, value)) ADD_FAILURE() << "odd number of lines";
        dxf.pairs.push_back({std::stoi(trim(code)), trim(value)});
    }
    std::string section;
    for (std::size_t i = 0; i < dxf.pairs.size(); ++i) {
        const Pair& p = dxf.pairs[i];
        if (p.code == 999) continue;
        if (p.code == 0 && p.value == "SECTION") {
            EXPECT_EQ(dxf.pairs.at(i + 1).code, 2);
            section = dxf.pairs.at(++i).value;
            dxf.sections[section];
            continue;
        }
        if (p.code == 0 && (p.value == "ENDSEC" || p.value == "EOF")) {
            section.clear();
            continue;
        }
        EXPECT_FALSE(section.empty())
            << "group " << p.code << " " << p.value << " outside sections";
        auto& records = dxf.sections[section];
        if (section == "HEADER" && p.code == 9) {
            records.push_back({p.value, {}});
        } else if (p.code == 0) {
            records.push_back({p.value, {}});
        } else if (!records.empty()) {
            records.back().groups.push_back(p);
        }
    }
    for (const auto& r : dxf.sections["TABLES"]) {
        if (r.type == "LAYER") dxf.layer_colours[r.get(2)] = std::stoi(r.get(62, "0"));
        if (r.type == "LTYPE") dxf.linetypes.push_back(r.get(2));
    }
    dxf.entities = dxf.sections["ENTITIES"];
    Polyline* open = nullptr;
    for (const auto& e : dxf.entities) {
        if (e.type == "POLYLINE") {
            dxf.polylines.push_back({e.get(8), e.get(6), (std::stoi(e.get(70, "0")) & 1) != 0, {}});
            EXPECT_EQ(e.get(66), "1");
            open = &dxf.polylines.back();
        } else if (e.type == "VERTEX") {
            EXPECT_NE(open, nullptr) << "VERTEX outside a POLYLINE";
            if (open) open->vertices.push_back(e.point(10));
        } else if (e.type == "SEQEND") {
            EXPECT_NE(open, nullptr);
            open = nullptr;
        }
    }
    EXPECT_EQ(open, nullptr) << "POLYLINE without SEQEND";
    return dxf;
}

double area(const std::vector<Vec2>& polygon) { return std::abs(model::polygon_area(polygon)); }

std::size_t count(const std::vector<std::string>& texts, const std::string& what) {
    return std::count(texts.begin(), texts.end(), what);
}

Dxf write_and_parse(const model::FloorPlan& plan, const std::string& name,
                    const DxfOptions& options = {}) {
    std::string dir = temp_dir(name);
    write_dxf(plan, dir + "/plan.dxf", options);
    std::string text = read_text(dir + "/plan.dxf");
    for (unsigned char c : text) EXPECT_LT(c, 0x80) << "non-ASCII byte";
    int files = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++files;
    EXPECT_EQ(files, 1) << "temporary file left behind";
    return parse(text);
}

void expect_structure(const Dxf& dxf) {
    ASSERT_FALSE(dxf.pairs.empty());
    EXPECT_EQ(dxf.pairs.back().code, 0);
    EXPECT_EQ(dxf.pairs.back().value, "EOF");
    for (const char* s : {"HEADER", "TABLES", "BLOCKS", "ENTITIES"}) {
        EXPECT_TRUE(dxf.sections.count(s)) << s;
    }
    EXPECT_EQ(dxf.header("$ACADVER", 1), "AC1009");
    for (const char* layer : {"WALLS", "DOORS", "WINDOWS", "ROOMS", "DIMENSIONS", "TEXT"}) {
        ASSERT_TRUE(dxf.layer_colours.count(layer)) << layer;
        EXPECT_GT(dxf.layer_colours.at(layer), 0);
    }
    EXPECT_NE(std::find(dxf.linetypes.begin(), dxf.linetypes.end(), "CONTINUOUS"),
              dxf.linetypes.end());
    Vec2 lo(std::stod(dxf.header("$EXTMIN", 10)), std::stod(dxf.header("$EXTMIN", 20)));
    Vec2 hi(std::stod(dxf.header("$EXTMAX", 10)), std::stod(dxf.header("$EXTMAX", 20)));
    for (const auto& e : dxf.entities) {
        std::string layer = e.get(8);
        EXPECT_TRUE(dxf.layer_colours.count(layer)) << e.type << " on undeclared layer " << layer;
        std::string linetype = e.get(6);
        if (!linetype.empty()) {
            EXPECT_NE(std::find(dxf.linetypes.begin(), dxf.linetypes.end(), linetype),
                      dxf.linetypes.end());
        }
        if (e.type == "LINE" || e.type == "VERTEX" || e.type == "TEXT" || e.type == "ARC") {
            Vec2 p = e.point(10);
            EXPECT_TRUE(p.x() >= lo.x() - 1e-6 && p.x() <= hi.x() + 1e-6 &&
                        p.y() >= lo.y() - 1e-6 && p.y() <= hi.y() + 1e-6)
                << e.type << " outside $EXTMIN/$EXTMAX";
        }
        if (e.type == "TEXT") {
            EXPECT_GT(e.num(40), 0);
            EXPECT_FALSE(e.get(1).empty());
        }
    }
}

TEST(Dxf, RectangularRoom) {
    auto plan = test_plans::rectangular_room();
    Dxf dxf = write_and_parse(plan, "rect");
    expect_structure(dxf);
    // Walls: the door and the window each split one wall in two, so 6 closed outlines.
    auto walls = dxf.polylines_on("WALLS");
    ASSERT_EQ(walls.size(), 6u);
    double wall_area = 0;
    for (const auto& w : walls) {
        EXPECT_TRUE(w.closed);
        EXPECT_EQ(w.vertices.size(), 4u);
        EXPECT_TRUE(w.linetype.empty());
        wall_area += area(w.vertices);
    }
    // Mitred at the corners, the outlines tile the ring between the 4.4 × 3.6 m outside and the
    // 4.0 × 3.2 m inside without overlap, less the 0.9 m door and the 1.4 m window.
    EXPECT_NEAR(wall_area, 4.4 * 3.6 - 4.0 * 3.2 - (0.9 + 1.4) * 0.2, 1e-6);
    // Every outline corner lies on a face: the outer or inner rectangle.
    for (const auto& w : walls) {
        for (const auto& p : w.vertices) {
            bool on_x = std::abs(p.x() + 0.1) < 1e-9 || std::abs(p.x() - 4.3) < 1e-9 ||
                        std::abs(p.x() - 0.1) < 1e-9 || std::abs(p.x() - 4.1) < 1e-9;
            bool on_y = std::abs(p.y() + 0.1) < 1e-9 || std::abs(p.y() - 3.5) < 1e-9 ||
                        std::abs(p.y() - 0.1) < 1e-9 || std::abs(p.y() - 3.3) < 1e-9;
            EXPECT_TRUE(on_x || on_y) << p.transpose();
        }
    }

    auto arcs = dxf.of("ARC", "DOORS");
    ASSERT_EQ(arcs.size(), 1u);
    EXPECT_NEAR(arcs[0]->num(40), 0.9, 1e-9);
    double sweep = std::fmod(arcs[0]->num(51) - arcs[0]->num(50) + 360, 360);
    EXPECT_NEAR(sweep, 90, 1e-6);
    // Hinge at the door's west jamb on the inner face of the south wall (y = +0.1).
    EXPECT_NEAR(arcs[0]->point(10).x(), 0.55, 1e-9);
    EXPECT_NEAR(arcs[0]->point(10).y(), 0.1, 1e-9);
    ASSERT_EQ(dxf.of("LINE", "DOORS").size(), 1u);
    EXPECT_NEAR(
        (dxf.of("LINE", "DOORS")[0]->point(11) - dxf.of("LINE", "DOORS")[0]->point(10)).norm(), 0.9,
        1e-9);
    auto windows = dxf.of("LINE", "WINDOWS");
    ASSERT_EQ(windows.size(), 3u);
    for (const auto* line : windows) {
        EXPECT_NEAR((line->point(11) - line->point(10)).norm(), 1.4, 1e-9);
    }

    auto rooms = dxf.polylines_on("ROOMS");
    ASSERT_EQ(rooms.size(), 1u);
    EXPECT_TRUE(rooms[0].closed);
    EXPECT_NEAR(area(rooms[0].vertices), 12.8, 1e-9);

    auto labels = dxf.texts("TEXT");
    EXPECT_EQ(count(labels, "Living room"), 1u);
    EXPECT_EQ(count(labels, "12.80 m\\U+00B2"), 1u);
    EXPECT_EQ(count(labels, "3.20 \\U+00D7 4.00 m"), 1u);
    EXPECT_EQ(count(labels, "h 2.60 m"), 1u);
    EXPECT_EQ(count(labels, "Ground floor"), 1u);
}

// The drawing's dimensions as DIMENSION entities on their layer, each with its block: the overall
// 4.40 × 3.60 once each and the two chains past the door and the window.
TEST(Dxf, RectangularRoomDimensions) {
    Dxf dxf = write_and_parse(test_plans::rectangular_room(), "rect_dims");
    auto dims = dxf.of("DIMENSION", "DIMENSIONS");
    std::vector<std::string> values;
    for (const auto* d : dims) values.push_back(d->get(1));
    std::sort(values.begin(), values.end());
    EXPECT_EQ(values, (std::vector<std::string>{"0.65", "0.90", "1.10", "1.40", "1.90", "2.85",
                                                "3.60", "4.40"}));
    for (const auto* d : dims) {
        // Linear along its line (50), text where the drawing put it; the measured points 13/14
        // as far apart along the line as the value says, the line through 10 across from 14.
        EXPECT_EQ(d->get(70), "128");
        double rad = d->num(50) * 3.14159265358979323846 / 180;
        Vec2 u(std::cos(rad), std::sin(rad));
        Vec2 a = d->point(13), b = d->point(14);
        EXPECT_NEAR(std::abs((b - a).dot(u)), std::stod(d->get(1)), 0.005);
        EXPECT_NEAR((d->point(10) - b).dot(u), 0, 1e-6);
        EXPECT_EQ(d->get(3), "STANDARD");
        bool block = false;
        for (const auto& r : dxf.sections.at("BLOCKS")) block = block || r.get(2) == d->get(2);
        EXPECT_TRUE(block) << "no block " << d->get(2);
    }
    EXPECT_EQ(dxf.header("$DIMTIH", 70), "0");
    EXPECT_GT(std::stod(dxf.header("$DIMTSZ", 40)), 0);
}

// plan.dxf is the drawing of plan.pdf: the level turned square to the page, in metres.
TEST(Dxf, TurnedLikeTheDrawing) {
    auto plan = test_plans::apartment(30);
    model::set_drawing_rotations(plan, "building");
    Dxf dxf = write_and_parse(plan, "turned");
    expect_structure(dxf);
    for (const auto& w : dxf.polylines_on("WALLS")) {
        for (std::size_t i = 0; i < w.vertices.size(); ++i) {
            Vec2 e = w.vertices[(i + 1) % w.vertices.size()] - w.vertices[i];
            if (e.norm() > 0.5) {
                EXPECT_LT(std::min(std::abs(e.x()), std::abs(e.y())), 1e-5);
            }
        }
    }
    double rooms = 0;
    for (const auto& r : dxf.polylines_on("ROOMS")) rooms += area(r.vertices);
    double expected = 0;
    for (const auto& r : plan.levels[0].rooms) expected += r.area_m2;
    EXPECT_NEAR(rooms, expected, 1e-4);
    // Text reads left to right or bottom to top.
    for (const auto* text : dxf.of("TEXT", "TEXT")) {
        double angle = text->get(50).empty() ? 0 : text->num(50);
        EXPECT_GT(angle, -90 - 1e-9);
        EXPECT_LE(angle, 90 + 1e-9);
    }
}

TEST(Dxf, RotatedApartmentWithAssumedThickness) {
    auto plan = test_plans::apartment(30, false);
    Dxf dxf = write_and_parse(plan, "apartment");
    expect_structure(dxf);
    EXPECT_EQ(dxf.polylines_on("ROOMS").size(), 3u);
    EXPECT_EQ(dxf.of("ARC", "DOORS").size(), 3u);
    EXPECT_EQ(dxf.of("LINE", "WINDOWS").size(), 6u);
    int dashed = 0;
    for (const auto& w : dxf.polylines_on("WALLS")) dashed += w.linetype == "DASHED";
    // The two interior walls, i1 split by its two doors into three pieces.
    EXPECT_EQ(dashed, 4);
    EXPECT_NE(std::find(dxf.linetypes.begin(), dxf.linetypes.end(), "DASHED"), dxf.linetypes.end());
    auto labels = dxf.texts("TEXT");
    for (const char* name : {"Living", "Bath", "Bedroom"}) EXPECT_EQ(count(labels, name), 1u);
}

TEST(Dxf, LShapedLabelInTheWidePart) {
    auto plan = test_plans::l_shaped_room();
    Dxf dxf = write_and_parse(plan, "l");
    // Mitred at the five outer corners and the inner one, the outlines tile the ring between the
    // outer L (6.15 × 2.65 + 3.15 × 2.5) and the room, less the 0.8 m door and 1.2 m window.
    double wall_area = 0;
    for (const auto& w : dxf.polylines_on("WALLS")) wall_area += area(w.vertices);
    double ring = 6.15 * 2.65 + 3.15 * 2.5 - area(plan.levels[0].rooms[0].polygon);
    EXPECT_NEAR(wall_area, ring - (0.8 + 1.2) * 0.15, 1e-6);
    const auto& polygon = plan.levels[0].rooms[0].polygon;
    for (const auto* text : dxf.of("TEXT", "TEXT")) {
        if (text->get(1) != "Studio") continue;
        Vec2 at = text->point(11);
        EXPECT_TRUE(model::polygon_area(polygon) > 0);
        double clearance = 1e9;
        for (std::size_t i = 0; i < polygon.size(); ++i) {
            Vec2 a = polygon[i], b = polygon[(i + 1) % polygon.size()];
            double t = std::clamp((at - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
            clearance = std::min(clearance, (a + t * (b - a) - at).norm());
        }
        EXPECT_GT(clearance, 1.0);
        return;
    }
    ADD_FAILURE() << "no Studio label";
}

TEST(Dxf, TwoLevelsSideBySide) {
    Dxf dxf = write_and_parse(test_plans::two_levels(), "two");
    expect_structure(dxf);
    auto rooms = dxf.polylines_on("ROOMS");
    ASSERT_EQ(rooms.size(), 2u);
    double first_max = -1e9, second_min = 1e9;
    for (const auto& p : rooms[0].vertices) first_max = std::max(first_max, p.x());
    for (const auto& p : rooms[1].vertices) second_min = std::min(second_min, p.x());
    EXPECT_GT(second_min, first_max + 3.0);
    EXPECT_NEAR(area(rooms[1].vertices),
                area(test_plans::l_shaped_room().levels[0].rooms[0].polygon), 1e-9);
    auto labels = dxf.texts("TEXT");
    EXPECT_EQ(count(labels, "Ground floor"), 1u);
    EXPECT_EQ(count(labels, "First floor"), 1u);

    DxfOptions options;
    options.level = 1;
    Dxf one = write_and_parse(test_plans::two_levels(), "one", options);
    EXPECT_EQ(one.polylines_on("ROOMS").size(), 1u);
    EXPECT_EQ(count(one.texts("TEXT"), "Ground floor"), 0u);
}

TEST(Dxf, CentimetreTexts) {
    DxfOptions options;
    options.units = "cm";
    Dxf dxf = write_and_parse(test_plans::rectangular_room(), "cm", options);
    std::vector<std::string> values;
    for (const auto* d : dxf.of("DIMENSION", "DIMENSIONS")) values.push_back(d->get(1));
    EXPECT_EQ(count(values, "440"), 1u);
    EXPECT_EQ(count(values, "360"), 1u);
    EXPECT_EQ(count(dxf.texts("TEXT"), "320 \\U+00D7 400 cm"), 1u);
    // Geometry stays in metres.
    EXPECT_NEAR(area(dxf.polylines_on("ROOMS")[0].vertices), 12.8, 1e-9);
}

TEST(Dxf, EmptyPlanIsAValidFileWithANote) {
    Dxf dxf = write_and_parse(model::FloorPlan{}, "empty");
    expect_structure(dxf);
    ASSERT_EQ(dxf.entities.size(), 1u);
    EXPECT_NE(dxf.entities[0].get(1).find("no walls or rooms"), std::string::npos);
}

TEST(Dxf, NonFiniteGeometryIsLeftOut) {
    auto plan = test_plans::rectangular_room();
    double nan = std::nan("");
    auto& level = plan.levels[0];
    level.walls.push_back(test_plans::wall("bad", {nan, 0}, {1, 1}));
    level.walls[2].thickness_m = nan;
    level.rooms.push_back(test_plans::room("bad", "Ghost", {{0, 0}, {1, nan}, {1, 1}}));
    level.openings.push_back(
        test_plans::opening("bad", model::OpeningType::kWindow, "w1", {nan, 0}, 1));
    std::string dir = temp_dir("nan");
    write_dxf(plan, dir + "/plan.dxf");
    std::string text = read_text(dir + "/plan.dxf");
    EXPECT_EQ(text.find("nan"), std::string::npos);
    EXPECT_EQ(text.find("inf"), std::string::npos);
    Dxf dxf = parse(text);
    expect_structure(dxf);
    EXPECT_EQ(dxf.polylines_on("ROOMS").size(), 1u);
    EXPECT_EQ(count(dxf.texts("TEXT"), "Ghost"), 0u);
    int dashed = 0;
    for (const auto& w : dxf.polylines_on("WALLS")) dashed += w.linetype == "DASHED";
    EXPECT_EQ(dashed, 2);  // the north wall, split by its window, now of assumed thickness
}

TEST(Dxf, AbsurdCoordinatesAreLeftOut) {
    auto plan = test_plans::rectangular_room();
    plan.levels[0].walls.push_back(test_plans::wall("far", {1e300, 0}, {0, 1}));
    Dxf dxf = write_and_parse(plan, "far");
    expect_structure(dxf);
    EXPECT_EQ(dxf.polylines_on("WALLS").size(), 6u);
    EXPECT_LT(std::abs(std::stod(dxf.header("$EXTMAX", 10))), 100);
}

TEST(Dxf, BadOptions) {
    DxfOptions options;
    options.units = "in";
    EXPECT_THROW(options.validate(), UsageError);
    options = {};
    options.default_wall_thickness_m = 0;
    EXPECT_THROW(options.validate(), UsageError);
    options = {};
    options.level = 2;
    EXPECT_THROW(write_dxf(test_plans::rectangular_room(), temp_dir("lvl") + "/plan.dxf", options),
                 UsageError);
    EXPECT_THROW(write_dxf(test_plans::rectangular_room(), "/nonexistent-dir/x/plan.dxf"),
                 OutputError);
    EXPECT_NO_THROW(DxfOptions{}.validate());
}

}  // namespace
}  // namespace floorscan::exporter
