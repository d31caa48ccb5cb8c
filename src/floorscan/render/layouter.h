#pragma once

// The level layout's working state, shared by its steps (layout.cpp: walls, rooms and the page;
// doors.cpp: door swings; dimensions.cpp: chains, overall and interior dimensions; labels.cpp:
// room labels). Internal to render/.

#include <string>
#include <vector>

#include "floorscan/model/wall_outline.h"
#include "floorscan/render/layout.h"
#include "floorscan/render/occupancy.h"

namespace floorscan::render {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTextPadPt = 1.5;  // clearance kept around every label
double readable_angle(const Vec2& page_direction);
// The text's box grown by kTextPadPt on every side.
Polygon padded_box(const TextBlock& block);

// A dimension to place, in the drawing frame: the measured points (on a wall face or room side),
// where its line runs (parallel to them) and on which side of the line its text sits.
struct DimensionRequest {
    Vec2 from = Vec2::Zero(), to = Vec2::Zero();
    Vec2 line_from = Vec2::Zero(), line_to = Vec2::Zero();
    Vec2 text_side = Vec2::UnitY();  // unit, drawing frame: the text sits this way off the line
    double value_m = 0;
    DimensionKind kind = DimensionKind::kChain;
    bool text_beyond_from = false;  // the text may also sit past `from` / `to` along the line
    bool text_beyond_to = false;
    const Polygon* inside = nullptr;  // page polygon that line and text must stay inside
};

// A point of an exterior chain: where along the side's axis, and the face point its extension
// line starts from (drawing frame).
struct ChainPoint {
    double along = 0;
    Vec2 at = Vec2::Zero();
    bool corner = true;  // a corner of the outline; else an opening's jamb
};

using ChainSpans = std::vector<std::pair<ChainPoint, ChainPoint>>;

// One side of the building in the drawing frame: bottom, left, top or right.
struct SideAxes {
    Vec2 outward;
    Vec2 along;
    int axis;  // 0: spans along x, 1: along y
};

class LevelLayouter {
public:
    // `level` in its drawing frame, turned by `rotation_deg` from the plan's.
    LevelLayouter(const model::Level& level, double rotation_deg, const RenderOptions& options,
                  const TextMeasure& measure, std::string empty_note)
        : level_(level), options_(options), measure_(measure), empty_note_(std::move(empty_note)) {
        out_.drawing_rotation_deg = rotation_deg;
    }

    LevelLayout run();

private:
    // layout.cpp
    void collect_walls();
    void build_wall_and_room_shapes();
    bool inside_any_room(const Vec2& p) const;
    const model::Room* room_at(const Vec2& p) const;
    bool faces_room(const model::WallOutline& wall, int side) const;
    void finish_page();
    void set_scale_bar();
    void set_title_lines();
    Vec2 page(const Vec2& p) const { return transform_.to_page(p); }
    double pt_to_m(double pt) const { return pt / transform_.points_per_metre; }

    // doors.cpp
    void place_doors();
    OpeningShape door_shape(const model::OpeningOnWall& o, int side, bool hinge_at_s0) const;
    double door_cost(const model::OpeningOnWall& o, const OpeningShape& shape) const;
    void place_other_openings();

    // dimensions.cpp (placement) and chains.cpp (what the exterior chains measure)
    std::vector<SideAxes> sides() const;
    int axis_of(const Vec2& direction) const;  // 0, 1 (the axes of sides()) or -1: oblique
    std::pair<double, double> along_axis(int axis, const Vec2& a, const Vec2& b) const;
    void place_exterior_dimensions();
    void place_oblique_wall_dimensions();
    void place_interior_dimensions();
    std::vector<ChainPoint> chain_points(const SideAxes& side) const;
    ChainSpans overall_span(const SideAxes& side) const;
    double outermost_depth(const SideAxes& side) const;
    bool visible_from_outside(const model::WallOutline& w, int side) const;
    // Places the spans on the first of `rows` rows (from `first_row`) where their lines are
    // free; a span whose text finds no place merges with its shorter neighbour. Returns the
    // row used, or -1.
    int place_chain(const SideAxes& side, ChainSpans spans, DimensionKind kind, int first_row,
                    int rows);
    DimensionRequest chain_request(const SideAxes& side, double depth, const ChainSpans& spans,
                                   std::size_t i, DimensionKind kind) const;
    bool chain_shapes(const SideAxes& side, double depth, ChainSpans& spans, DimensionKind kind,
                      std::vector<DimensionShape>& shapes);
    void merge_span(ChainSpans& spans, std::size_t i);
    std::vector<DimensionRequest> offset_rows(const Vec2& a, const Vec2& b, const Vec2& side,
                                              double first_row_pt, int rows,
                                              DimensionKind kind) const;
    bool place_single(const std::vector<DimensionRequest>& rows);
    DimensionShape shape_of(const DimensionRequest& request) const;
    std::vector<TextBlock> text_candidates(const DimensionRequest& request,
                                           const DimensionShape& shape) const;
    bool line_is_free(const DimensionShape& shape, const Polygon* inside) const;
    void commit(DimensionShape shape, int chain);
    bool span_is_new(int axis, double lo, double hi) const;
    void add_span(int axis, double lo, double hi);

    // labels.cpp
    void place_room_labels();

    const model::Level& level_;  // in its drawing frame
    const RenderOptions& options_;
    const TextMeasure& measure_;
    std::string empty_note_;
    LevelLayout out_;
    PageTransform transform_;
    model::LevelOutlines outlines_;
    Occupancy solid_;      // walls and door swings
    Occupancy text_;       // placed labels and dimension values
    LineOccupancy lines_;  // dimension and extension lines
    Vec2 centroid_ = Vec2::Zero();
    double extent_m_ = 0;  // diagonal of the level's bounding box
    double axes_rad_ = 0;  // the building's axes in the drawing frame (0 when turned square)
    struct Span {
        int axis;  // 0: along x, 1: along y, 2+: an oblique direction
        double lo, hi;
    };
    std::vector<Span> spans_;  // dimensioned so far: one dimension per distinct span
    int next_chain_ = 0;
};

}  // namespace floorscan::render
