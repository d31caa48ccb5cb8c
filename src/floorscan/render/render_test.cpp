#include "floorscan/render/render.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <regex>

#include "floorscan/core/error.h"
#include "floorscan/render/underlay.h"
#include "support/sample_plans.h"
#include "support/test_support.h"

namespace floorscan::render {
namespace {

using testing::read_text;
using testing::temp_dir;

struct PngSize {
    std::uint32_t width = 0, height = 0;
};

// The IHDR chunk follows the 8-byte signature: length, "IHDR", width, height (big endian).
PngSize png_size(const std::string& bytes) {
    auto be32 = [&](std::size_t at) {
        return (std::uint32_t(std::uint8_t(bytes[at])) << 24) |
               (std::uint32_t(std::uint8_t(bytes[at + 1])) << 16) |
               (std::uint32_t(std::uint8_t(bytes[at + 2])) << 8) | std::uint8_t(bytes[at + 3]);
    };
    if (bytes.size() < 24 || bytes.compare(12, 4, "IHDR") != 0) return {};
    return {be32(16), be32(20)};
}

bool png_signature(const std::string& bytes) {
    return bytes.size() > 8 && bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0;
}

// Balanced start and end tags, ignoring self-closing ones, comments and the prolog.
bool xml_balanced(const std::string& xml) {
    std::vector<std::string> stack;
    std::size_t pos = 0;
    while ((pos = xml.find('<', pos)) != std::string::npos) {
        std::size_t end = xml.find('>', pos);
        if (end == std::string::npos) return false;
        std::string tag = xml.substr(pos + 1, end - pos - 1);
        pos = end + 1;
        if (tag.empty() || tag[0] == '?' || tag[0] == '!') continue;
        if (tag.back() == '/') continue;
        std::string name = tag.substr(tag[0] == '/' ? 1 : 0);
        name = name.substr(0, name.find_first_of(" \t\n\r"));
        if (tag[0] == '/') {
            if (stack.empty() || stack.back() != name) return false;
            stack.pop_back();
        } else {
            stack.push_back(name);
        }
    }
    return stack.empty();
}

void expect_outputs(const std::string& dir) {
    std::string png = read_text(dir + "/plan.png");
    ASSERT_TRUE(png_signature(png));
    PngSize size = png_size(png);
    EXPECT_GT(size.width, 200u);
    EXPECT_GT(size.height, 200u);
    std::string svg = read_text(dir + "/plan.svg");
    EXPECT_NE(svg.find("<svg"), std::string::npos);
    EXPECT_TRUE(xml_balanced(svg));
    std::string pdf = read_text(dir + "/plan.pdf");
    ASSERT_GT(pdf.size(), 1000u);
    EXPECT_EQ(pdf.compare(0, 5, "%PDF-"), 0);
    EXPECT_NE(pdf.find("%%EOF"), std::string::npos);
    // cairo embeds the subset of the font it drew the labels with.
    EXPECT_NE(pdf.find("DejaVuSans"), std::string::npos);
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
        std::string name = entry.path().filename().string();
        bool level_png = name.rfind("plan-level", 0) == 0 && name.size() > 14 &&
                         name.compare(name.size() - 4, 4, ".png") == 0;
        EXPECT_TRUE(name == "plan.svg" || name == "plan.png" || name == "plan.pdf" ||
                    name == "plan.html" || name == "plan-over-scan.png" || level_png)
            << "stray file " << name;
    }
}

std::size_t count(const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (auto pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + 1)) ++n;
    return n;
}

TEST(RenderPlan, RectangularRoomWritesThreeAgreeingFiles) {
    std::string dir = temp_dir("rect");
    render_plan(test_plans::rectangular_room(), dir);
    expect_outputs(dir);
    std::string svg = read_text(dir + "/plan.svg");
    EXPECT_NE(svg.find(">Living room</text>"), std::string::npos);
    // Interior 4.0 × 3.2 m.
    EXPECT_NE(svg.find(">12.80 m\u00b2</text>"), std::string::npos);
    EXPECT_NE(svg.find(">3.20 \u00d7 4.00 m</text>"), std::string::npos);
    EXPECT_NE(svg.find(">Ground floor</text>"), std::string::npos);
    // The overall extent (outer faces) once each way, never repeated.
    EXPECT_EQ(count(svg, ">4.40</text>"), 1u);
    EXPECT_EQ(count(svg, ">3.60</text>"), 1u);
    // Layers a viewer can switch; the scan's are there but off, and empty without a scan.
    for (const char* layer : {"rooms", "walls", "observed", "openings", "dimensions", "labels"}) {
        EXPECT_NE(svg.find(std::string("data-layer=\"") + layer + "\""), std::string::npos)
            << layer;
    }
    EXPECT_NE(svg.find("data-room=\"0\""), std::string::npos);
    EXPECT_NE(svg.find("data-wall=\"3\""), std::string::npos);
    EXPECT_EQ(svg.find("<image"), std::string::npos);
    EXPECT_FALSE(std::filesystem::exists(dir + "/plan-over-scan.png"));
    std::string html = read_text(dir + "/plan.html");
    EXPECT_NE(html.find("<svg"), std::string::npos);
    EXPECT_NE(html.find("REVISION"), std::string::npos);  // three.js, inlined
    EXPECT_EQ(html.find("src=\"http"), std::string::npos);
}

// A scan under the plan: a ring of points along the walls at wall height.
ScanUnderlay ring_underlay(const model::FloorPlan& plan) {
    PointCloud cloud;
    for (int i = 0; i < 4000; ++i) {
        double t = i / 4000.0 * 4;
        Vec3f p = t < 1   ? Vec3f(4.2f * t, 0, 1.5f)
                  : t < 2 ? Vec3f(4.2f, 3.4f * (t - 1), 1.5f)
                  : t < 3 ? Vec3f(4.2f * (3 - t), 3.4f, 1.5f)
                          : Vec3f(0, 3.4f * (4 - t), 1.5f);
        cloud.positions.push_back(p);
        cloud.positions.push_back(p + Vec3f(0, 0, 1.0f));  // above the slice
    }
    return scan_underlay(cloud, storey_heights(plan));
}

TEST(RenderPlan, ScanUnderlayGivesPlanOverScanAndAnSvgLayer) {
    auto plan = test_plans::rectangular_room();
    ScanUnderlay underlay = ring_underlay(plan);
    ASSERT_EQ(underlay.levels.size(), 1u);
    const DensityRaster& r = underlay.levels[0];
    EXPECT_NEAR(r.cell_m, 0.02, 1e-12);
    // The walls' extent and 0.5 m around it.
    EXPECT_NEAR(r.origin.x(), -0.5, 1e-9);
    EXPECT_NEAR(r.origin.y(), -0.5, 1e-9);
    EXPECT_NEAR(r.width * r.cell_m, 5.2, 0.03);
    EXPECT_NEAR(r.height * r.cell_m, 4.4, 0.03);
    double total = 0;
    for (float c : r.count) total += c;
    EXPECT_EQ(total, 4000);  // the points above the slice are left out
    // Without a box, the slice's own extent.
    std::vector<StoreyHeights> bare{{0, 2.6}};
    PointCloud few;
    few.positions = {Vec3f(1, 2, 1.5f), Vec3f(3, 1, 1.2f), Vec3f(9, 9, 0.2f)};
    ScanUnderlay bare_underlay = scan_underlay(few, bare);
    const DensityRaster& b = bare_underlay.levels[0];
    EXPECT_NEAR(b.origin.x(), 1, 1e-6);
    EXPECT_NEAR(b.width * b.cell_m, 2, 0.03);
    EXPECT_EQ(underlay.points.size(), 4000u);  // the ceiling-high half is left out of the 3D view
    std::string dir = temp_dir("underlay");
    render_plan(plan, dir, {}, &underlay);
    expect_outputs(dir);
    EXPECT_TRUE(png_signature(read_text(dir + "/plan-over-scan.png")));
    std::string svg = read_text(dir + "/plan.svg");
    auto layer = svg.find("data-layer=\"underlay\"");
    ASSERT_NE(layer, std::string::npos);
    EXPECT_NE(svg.find("data:image/png;base64,", layer), std::string::npos);
    EXPECT_NE(svg.rfind("display:none", svg.find('>', layer)), std::string::npos);
}

double attribute(const std::string& text, const std::string& name) {
    auto at = text.find(name + "=\"");
    return at == std::string::npos ? -1 : std::stod(text.substr(at + name.size() + 2));
}

TEST(RenderPlan, SvgPngAndPdfHaveOnePageSize) {
    std::string dir = temp_dir("sizes");
    render_plan(test_plans::l_shaped_room(), dir);
    std::string svg = read_text(dir + "/plan.svg");
    double width = attribute(svg, "width"), height = attribute(svg, "height");
    ASSERT_GT(width, 100);
    ASSERT_GT(height, 100);
    std::string pdf = read_text(dir + "/plan.pdf");
    std::smatch box;
    ASSERT_TRUE(
        std::regex_search(pdf, box, std::regex(R"(/MediaBox \[ *0 0 ([0-9.]+) ([0-9.]+) *\])")));
    EXPECT_NEAR(std::stod(box[1]), width, 1e-3);
    EXPECT_NEAR(std::stod(box[2]), height, 1e-3);
    PngSize png = png_size(read_text(dir + "/plan.png"));
    // The same page, scaled to at least 100 px per plan metre (1:50 puts 56.7 pt in a metre).
    EXPECT_NEAR(png.width / width, png.height / height, 0.01);
    EXPECT_GE(png.width / width, 100 / (72 / 0.0254 / 50) - 0.01);
}

TEST(RenderPlan, CentimetresShowInLabelsAndDimensions) {
    std::string dir = temp_dir("cm");
    RenderOptions options;
    options.units = "cm";
    render_plan(test_plans::rectangular_room(), dir, options);
    std::string svg = read_text(dir + "/plan.svg");
    EXPECT_NE(svg.find(">440</text>"), std::string::npos);
    EXPECT_NE(svg.find(">320 \u00d7 400 cm</text>"), std::string::npos);
    EXPECT_NE(svg.find(">12.80 m\u00b2</text>"), std::string::npos);
}

TEST(RenderPlan, TwoLevelsGiveTwoPdfPagesAndOneSheet) {
    std::string dir = temp_dir("two");
    render_plan(test_plans::two_levels(), dir);
    expect_outputs(dir);
    std::string pdf = read_text(dir + "/plan.pdf");
    EXPECT_NE(pdf.find("/Count 2"), std::string::npos);
    std::string svg = read_text(dir + "/plan.svg");
    EXPECT_NE(svg.find(">Ground floor</text>"), std::string::npos);
    EXPECT_NE(svg.find(">First floor</text>"), std::string::npos);
    EXPECT_NE(svg.find(">Studio</text>"), std::string::npos);
    // One PNG per level besides the sheet.
    EXPECT_TRUE(png_signature(read_text(dir + "/plan-level1.png")));
    EXPECT_TRUE(png_signature(read_text(dir + "/plan-level2.png")));
    EXPECT_LT(png_size(read_text(dir + "/plan-level1.png")).width,
              png_size(read_text(dir + "/plan.png")).width);

    std::string one = temp_dir("one");
    RenderOptions options;
    options.level = 1;
    render_plan(test_plans::two_levels(), one, options);
    std::string svg1 = read_text(one + "/plan.svg");
    EXPECT_EQ(svg1.find(">Ground floor</text>"), std::string::npos);
    EXPECT_NE(svg1.find(">First floor</text>"), std::string::npos);
    EXPECT_NE(read_text(one + "/plan.pdf").find("/Count 1"), std::string::npos);
}

TEST(RenderPlan, RotatedApartment) {
    std::string dir = temp_dir("apartment");
    render_plan(test_plans::apartment(30, false), dir);
    expect_outputs(dir);
    std::string svg = read_text(dir + "/plan.svg");
    for (const char* name : {"Living", "Bath", "Bedroom"}) {
        EXPECT_NE(svg.find(std::string(">") + name + "</text>"), std::string::npos) << name;
    }
}

TEST(RenderPlan, EmptyPlanIsAPageWithANote) {
    std::string dir = temp_dir("empty");
    render_plan(model::FloorPlan{}, dir);
    expect_outputs(dir);
    EXPECT_NE(read_text(dir + "/plan.svg").find(">Nothing to draw: the plan has no levels.<"),
              std::string::npos);

    model::FloorPlan plan;
    plan.levels.emplace_back();
    plan.levels[0].name = "Bare";
    std::string dir2 = temp_dir("bare");
    render_plan(plan, dir2);
    expect_outputs(dir2);
    std::string svg = read_text(dir2 + "/plan.svg");
    EXPECT_NE(svg.find(">Nothing to draw: no walls or rooms were found on this level.<"),
              std::string::npos);
    EXPECT_NE(svg.find(">Bare</text>"), std::string::npos);
}

TEST(RenderPlan, NonFiniteCoordinatesAreDroppedNotDrawn) {
    model::FloorPlan plan = test_plans::rectangular_room();
    double nan = std::numeric_limits<double>::quiet_NaN();
    double inf = std::numeric_limits<double>::infinity();
    auto& level = plan.levels[0];
    level.walls.push_back(test_plans::wall("bad", {nan, 0}, {1, inf}));
    level.walls[0].thickness_m = nan;
    level.rooms.push_back(test_plans::room("bad", "Ghost", {{0, 0}, {nan, 1}, {1, 1}}));
    level.openings.push_back(
        test_plans::opening("bad", model::OpeningType::kDoor, "w2", {inf, 1}, 0.8));
    level.ceiling_z = nan;
    std::string dir = temp_dir("nan");
    render_plan(plan, dir);
    expect_outputs(dir);
    std::string svg = read_text(dir + "/plan.svg");
    EXPECT_EQ(svg.find("Ghost"), std::string::npos);
    EXPECT_FALSE(std::regex_search(svg, std::regex("[^a-z](nan|inf)[^a-z]")));
    EXPECT_NE(svg.find(">Living room</text>"), std::string::npos);
}

TEST(RenderPlan, AbsurdCoordinatesAreDroppedNotDrawn) {
    model::FloorPlan plan = test_plans::rectangular_room();
    plan.levels[0].walls.push_back(test_plans::wall("far", {1e300, 0}, {-1e300, 1}));
    plan.levels[0].rooms.push_back(
        test_plans::room("far", "Far", {{0, 0}, {1e200, 0}, {1e200, 1e200}}));
    std::string dir = temp_dir("far");
    render_plan(plan, dir);
    expect_outputs(dir);
    std::string svg = read_text(dir + "/plan.svg");
    EXPECT_EQ(svg.find(">Far</text>"), std::string::npos);
    // The rest keeps its 1:50 scale.
    EXPECT_NE(svg.find("Scale 1:50 "), std::string::npos);
}

TEST(RenderPlan, BadOptionsAndLevelAreUsageErrors) {
    RenderOptions options;
    options.units = "ft";
    EXPECT_THROW(options.validate(), UsageError);
    options = {};
    options.png_max_side_px = 100000;
    EXPECT_THROW(options.validate(), UsageError);
    options = {};
    options.level = 3;
    EXPECT_THROW(render_plan(test_plans::rectangular_room(), temp_dir("lvl"), options), UsageError);
    EXPECT_NO_THROW(RenderOptions{}.validate());
}

TEST(RenderPlan, HugePlanPngIsCapped) {
    model::FloorPlan plan;
    model::Level level;
    level.name = "Warehouse";
    test_plans::walls_around(level, {{0, 0}, {400, 0}, {400, 250}, {0, 250}}, 0.3);
    plan.levels.push_back(level);
    RenderOptions options;
    options.png_max_side_px = 3000;
    options.png_max_megapixels = 4;
    std::string dir = temp_dir("huge");
    render_plan(plan, dir, options);
    PngSize size = png_size(read_text(dir + "/plan.png"));
    EXPECT_LE(size.width, 3000u);
    EXPECT_LE(size.height, 3000u);
    EXPECT_LE(double(size.width) * size.height, 4e6);
    EXPECT_GT(size.width, 1000u);
}

TEST(RenderPlan, PngHasAtLeastTheAskedResolution) {
    std::string dir = temp_dir("res");
    render_plan(test_plans::rectangular_room(), dir);
    PngSize size = png_size(read_text(dir + "/plan.png"));
    // 4.2 m of walls at ≥ 100 px per metre plus margins and dimensions.
    EXPECT_GE(size.width, 420u);
}

}  // namespace
}  // namespace floorscan::render
