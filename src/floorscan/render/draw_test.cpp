#include "floorscan/render/draw.h"

#include <gtest/gtest.h>

#include "support/sample_plans.h"

namespace floorscan::render {
namespace {

// Records what a drawing puts on the page: texts with their positions, and the groups.
struct RecordingCanvas : Canvas {
    struct Text {
        std::string text;
        Vec2 at;
        double size_pt;
    };
    std::vector<Text> texts;
    std::vector<std::string> hidden_layers;
    std::vector<Vec2> offsets{Vec2::Zero()};
    int depth = 0, paths = 0, images = 0;
    void begin_group(const std::string&, const std::string& label, bool hidden,
                     const std::vector<std::pair<std::string, std::string>>&) override {
        ++depth;
        if (hidden) hidden_layers.push_back(label);
    }
    void end_group() override { --depth; }
    void path(const Polygon&, bool, const Paint&) override { ++paths; }
    void text(const std::string& t, const Vec2& at, double, double size, bool, const Rgb&,
              Align) override {
        texts.push_back({t, at + offsets.back(), size});
    }
    void density(const DensityRaster&, const Vec2&, const Vec2&, const Vec2&) override { ++images; }
    void push_offset(const Vec2& o) override { offsets.push_back(offsets.back() + o); }
    void pop_offset() override { offsets.pop_back(); }
};

TEST(Draw, EveryTextIsLegibleAndOnThePage) {
    TextMeasure measure = cairo_text_measure();
    for (const auto& plan : {test_plans::rectangular_room(), test_plans::l_shaped_room(),
                             test_plans::apartment(30, false)}) {
        LevelLayout layout = layout_level(plan.levels[0], RenderOptions{}, measure);
        RecordingCanvas canvas;
        draw_level(canvas, layout, Vec2::Zero(), plan_layers());
        EXPECT_EQ(canvas.depth, 0);
        EXPECT_EQ(canvas.offsets.size(), 1u);
        std::size_t expected = 1 + layout.title_lines.size() + layout.dimensions.size();
        for (const auto& label : layout.room_labels) expected += label.lines.size();
        // Heading, title block, dimension values, room labels and at least the scale bar's ends.
        EXPECT_GE(canvas.texts.size(), expected + 2);
        for (const auto& t : canvas.texts) {
            EXPECT_GE(t.size_pt, 9) << t.text;
            EXPECT_GT(t.at.x(), 0) << t.text;
            EXPECT_GT(t.at.y(), 0) << t.text;
            EXPECT_LT(t.at.x(), layout.width) << t.text;
            EXPECT_LT(t.at.y(), layout.height) << t.text;
        }
    }
}

TEST(Draw, SvgLayersKeepTheUnderlayAndColouringHidden) {
    TextMeasure measure = cairo_text_measure();
    LevelLayout layout =
        layout_level(test_plans::rectangular_room().levels[0], RenderOptions{}, measure);
    RecordingCanvas canvas;
    draw_level(canvas, layout, Vec2::Zero(), svg_layers());
    EXPECT_EQ(canvas.hidden_layers,
              (std::vector<std::string>{"Scan underlay", "Walls by share seen"}));
    RecordingCanvas over;
    draw_level(over, layout, Vec2::Zero(), plan_over_scan_layers());
    EXPECT_TRUE(over.hidden_layers.empty());
    // No dimension values on the plan over the scan; the legend's texts instead.
    std::size_t values = 0;
    for (const auto& t : over.texts) {
        for (const auto& d : layout.dimensions) values += t.text == d.text.lines[0].text;
    }
    EXPECT_EQ(values, 0u);
}

TEST(Draw, ObservedColoursRunFromRedToGreen) {
    Rgb none = observed_colour(0), all = observed_colour(1), nan = observed_colour(std::nan(""));
    EXPECT_GT(none.r, none.g);
    EXPECT_GT(all.g, all.r);
    EXPECT_DOUBLE_EQ(nan.r, none.r);
    EXPECT_DOUBLE_EQ(observed_colour(2).g, all.g);
}

TEST(Draw, TextIsMeasuredAsDrawn) {
    TextMeasure measure = cairo_text_measure();
    TextSize small = measure({"3.45", 9, false});
    TextSize big = measure({"3.45", 18, false});
    TextSize bold = measure({"3.45", 9, true});
    EXPECT_GT(small.width, 10);
    EXPECT_NEAR(big.width, 2 * small.width, 0.05 * small.width);  // unhinted: scales linearly
    EXPECT_NEAR(big.height, 2 * small.height, 1e-6);
    EXPECT_GT(bold.width, small.width);
    EXPECT_GT(measure({"Living room", 9, false}).width, small.width);
}

}  // namespace
}  // namespace floorscan::render
