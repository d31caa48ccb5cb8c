#include "floorscan/export/ifc.h"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <map>

#include "floorscan/core/atomic_file.h"
#include "floorscan/core/error.h"
#include "floorscan/core/log.h"
#include "floorscan/core/version.h"
#include "floorscan/export/ifc_step.h"
#include "floorscan/model/wall_outline.h"

// IFC4 ADD2 TC1 entities and their attribute order as in the schema (buildingSMART, IFC4 ADD2
// TC1 EXPRESS); comments name the optional attributes left unset where that is not obvious.
namespace floorscan::exporter {

namespace {

using namespace step;
using model::Vec2;

// The time stamp as ISO 8601 text and seconds since the epoch (IfcTimeStamp).
std::pair<std::string, long long> parse_timestamp(const std::string& t) {
    std::time_t seconds = 0;
    if (t == "now") {
        seconds = std::time(nullptr);
    } else if (!t.empty()) {
        std::tm tm{};
        char extra = 0;
        if (std::sscanf(t.c_str(), "%4d-%2d-%2dT%2d:%2d:%2d%c", &tm.tm_year, &tm.tm_mon,
                        &tm.tm_mday, &tm.tm_hour, &tm.tm_min, &tm.tm_sec, &extra) < 6 ||
            (extra != 0 && extra != 'Z') || tm.tm_mon < 1 || tm.tm_mon > 12 || tm.tm_mday < 1 ||
            tm.tm_mday > 31 || tm.tm_hour > 23 || tm.tm_min > 59 || tm.tm_sec > 60) {
            throw UsageError("ifc", "", "timestamp",
                             "expected \"now\" or YYYY-MM-DDTHH:MM:SS (UTC), got \"" + t + "\"");
        }
        tm.tm_year -= 1900;
        tm.tm_mon -= 1;
        seconds = timegm(&tm);
    }
    std::tm utc{};
    gmtime_r(&seconds, &utc);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &utc);
    return {buf, static_cast<long long>(seconds)};
}

double wall_height(const model::Wall& wall, const model::Level& level, const IfcOptions& o) {
    if (std::isfinite(wall.height_m) && wall.height_m > 0) return wall.height_m;
    const double storey = level.ceiling_z - level.floor_z;
    return std::isfinite(storey) && storey > 0 ? storey : o.default_height_m;
}

class IfcWriter {
public:
    IfcWriter(const model::FloorPlan& plan, const IfcOptions& options, long long created)
        : plan_(plan), options_(options), guids_(plan.input.dump()), created_(created) {}

    StepFile run() {
        context();
        std::vector<int> storeys;
        for (std::size_t li = 0; li < plan_.levels.size(); ++li) storeys.push_back(level(li));
        aggregate("building storeys", building_, storeys);
        return std::move(file_);
    }

private:
    // IfcRoot's first four attributes: GlobalId, OwnerHistory, Name, Description.
    std::vector<std::string> root(const std::string& key, const std::string& name,
                                  const std::string& description = "") {
        return {text(guids_(key)), ref(owner_), name.empty() ? kUnset : text(name),
                description.empty() ? kUnset : text(description)};
    }
    int add(const std::string& type, std::vector<std::string> head,
            std::initializer_list<std::string> rest) {
        head.insert(head.end(), rest.begin(), rest.end());
        return file_.add(type, head);
    }

    int point(double x, double y, double z) {
        return file_.add("IFCCARTESIANPOINT", {reals({x, y, z})});
    }
    int point(const Vec2& p) { return file_.add("IFCCARTESIANPOINT", {reals({p.x(), p.y()})}); }
    int direction(double x, double y, double z) {
        return file_.add("IFCDIRECTION", {reals({x, y, z})});
    }
    // A placement at (x, y, z) whose x axis points along (dx, dy) in the horizontal.
    int axis_placement(double x, double y, double z, double dx = 1, double dy = 0) {
        if (dx == 1 && dy == 0)
            return file_.add("IFCAXIS2PLACEMENT3D", {ref(point(x, y, z)), kUnset, kUnset});
        return file_.add("IFCAXIS2PLACEMENT3D",
                         {ref(point(x, y, z)), ref(up_), ref(direction(dx, dy, 0))});
    }
    int local_placement(int relative_to, double x, double y, double z, double dx = 1,
                        double dy = 0) {
        return file_.add("IFCLOCALPLACEMENT", {relative_to ? ref(relative_to) : kUnset,
                                               ref(axis_placement(x, y, z, dx, dy))});
    }
    int extrusion(int profile, double z, double depth) {
        return file_.add("IFCEXTRUDEDAREASOLID",
                         {ref(profile), ref(axis_placement(0, 0, z)), ref(up_), real(depth)});
    }
    // A rectangle of x_size by y_size centred at (cx, cy), extruded from z by depth.
    int box(double cx, double cy, double x_size, double y_size, double z, double depth) {
        const int centre = file_.add("IFCAXIS2PLACEMENT2D", {ref(point(Vec2(cx, cy))), kUnset});
        const int profile =
            file_.add("IFCRECTANGLEPROFILEDEF",
                      {enumeration("AREA"), kUnset, ref(centre), real(x_size), real(y_size)});
        return extrusion(profile, z, depth);
    }
    int shape(int context, const char* identifier, const char* type,
              const std::vector<int>& items) {
        return file_.add("IFCSHAPEREPRESENTATION",
                         {ref(context), text(identifier), text(type), refs(items)});
    }
    int product_shape(const std::vector<int>& representations) {
        return file_.add("IFCPRODUCTDEFINITIONSHAPE", {kUnset, kUnset, refs(representations)});
    }
    void aggregate(const std::string& key, int whole, const std::vector<int>& parts) {
        if (!parts.empty())
            add("IFCRELAGGREGATES", root("aggregates/" + key, ""), {ref(whole), refs(parts)});
    }
    int quantity(const char* type, const char* name, double value) {
        return file_.add(type, {text(name), kUnset, kUnset, real(value), kUnset});
    }
    void quantities(const std::string& key, int element, const char* set_name,
                    const std::vector<int>& values) {
        const int set = add("IFCELEMENTQUANTITY", root("qto/" + key, set_name),
                            {text("BaseQuantities"), refs(values)});
        add("IFCRELDEFINESBYPROPERTIES", root("qto-rel/" + key, ""), {refs({element}), ref(set)});
    }

    void context();
    int level(std::size_t index);
    std::vector<int> walls(std::size_t index, int storey_placement, std::vector<int>& elements);
    int wall(std::size_t li, const model::Level& level, const model::LevelOutlines& outlines,
             std::size_t k, int storey_placement);
    void opening(std::size_t li, const model::Level& level, const model::OpeningOnWall& o,
                 const model::WallOutline& w, double height, int wall_id, int wall_placement,
                 std::vector<int>& elements);
    std::vector<int> spaces(std::size_t index, int storey_placement);
    void materials(std::size_t li, const model::LevelOutlines& outlines,
                   const std::vector<int>& wall_ids);

    const model::FloorPlan& plan_;
    const IfcOptions& options_;
    Guids guids_;
    long long created_;
    StepFile file_;
    int owner_ = 0, up_ = 0, body_ = 0, axis_ = 0, site_placement_ = 0, building_ = 0;
    int building_placement_ = 0;
    std::vector<int> wall_placements_;  // of the level being written, per outline
};

// Owner history, units, the model context with its Body and Axis subcontexts, project, site,
// building.
void IfcWriter::context() {
    const int person = file_.add(
        "IFCPERSON", {text("floorscan"), kUnset, kUnset, kUnset, kUnset, kUnset, kUnset, kUnset});
    const int org =
        file_.add("IFCORGANIZATION", {kUnset, text("floorscan"), kUnset, kUnset, kUnset});
    const int user = file_.add("IFCPERSONANDORGANIZATION", {ref(person), ref(org), kUnset});
    const int app = file_.add("IFCAPPLICATION",
                              {ref(org), text(kVersion), text("floorscan"), text("floorscan")});
    owner_ = file_.add("IFCOWNERHISTORY", {ref(user), ref(app), kUnset, enumeration("ADDED"),
                                           kUnset, kUnset, kUnset, integer(created_)});
    std::vector<int> units;
    for (const auto& [type, name] :
         std::vector<std::pair<const char*, const char*>>{{"LENGTHUNIT", "METRE"},
                                                          {"AREAUNIT", "SQUARE_METRE"},
                                                          {"VOLUMEUNIT", "CUBIC_METRE"},
                                                          {"PLANEANGLEUNIT", "RADIAN"}}) {
        units.push_back(
            file_.add("IFCSIUNIT", {kDerived, enumeration(type), kUnset, enumeration(name)}));
    }
    const int unit_assignment = file_.add("IFCUNITASSIGNMENT", {refs(units)});
    up_ = direction(0, 0, 1);
    const int world = axis_placement(0, 0, 0);
    const int north = file_.add("IFCDIRECTION", {reals({0, 1})});
    const int model = file_.add("IFCGEOMETRICREPRESENTATIONCONTEXT",
                                {kUnset, text("Model"), "3", real(1e-5), ref(world), ref(north)});
    auto sub = [&](const char* id, const char* view) {
        return file_.add("IFCGEOMETRICREPRESENTATIONSUBCONTEXT",
                         {text(id), text("Model"), kDerived, kDerived, kDerived, kDerived,
                          ref(model), kUnset, enumeration(view), kUnset});
    };
    body_ = sub("Body", "MODEL_VIEW");
    axis_ = sub("Axis", "GRAPH_VIEW");
    const int project = add("IFCPROJECT", root("project", options_.project_name),
                            {kUnset, kUnset, kUnset, refs({model}), ref(unit_assignment)});
    site_placement_ = local_placement(0, 0, 0, 0);
    const int site = add("IFCSITE", root("site", "Site"),
                         {kUnset, ref(site_placement_), kUnset, kUnset, enumeration("ELEMENT"),
                          kUnset, kUnset, kUnset, kUnset, kUnset});
    building_placement_ = local_placement(site_placement_, 0, 0, 0);
    building_ = add("IFCBUILDING", root("building", "Building"),
                    {kUnset, ref(building_placement_), kUnset, kUnset, enumeration("ELEMENT"),
                     kUnset, kUnset, kUnset});
    aggregate("project", project, {site});
    aggregate("site", site, {building_});
}

int IfcWriter::level(std::size_t li) {
    const model::Level& level = plan_.levels[li];
    const double elevation = std::isfinite(level.floor_z) ? level.floor_z : 0.0;
    const int placement = local_placement(building_placement_, 0, 0, elevation);
    const std::string name = level.name.empty() ? "Level " + std::to_string(li + 1) : level.name;
    const int storey =
        add("IFCBUILDINGSTOREY", root("storey/" + std::to_string(li), name),
            {kUnset, ref(placement), kUnset, kUnset, enumeration("ELEMENT"), real(elevation)});
    std::vector<int> elements;
    walls(li, placement, elements);
    if (!elements.empty()) {
        add("IFCRELCONTAINEDINSPATIALSTRUCTURE", root("contains/" + std::to_string(li), ""),
            {refs(elements), ref(storey)});
    }
    aggregate("storey/" + std::to_string(li), storey, spaces(li, placement));
    return storey;
}

std::vector<int> IfcWriter::walls(std::size_t li, int storey_placement,
                                  std::vector<int>& elements) {
    const model::Level& level = plan_.levels[li];
    const model::LevelOutlines outlines =
        model::wall_outlines(level, options_.default_wall_thickness_m);
    if (outlines.dropped_walls || outlines.dropped_openings ||
        !outlines.unplaced_openings.empty()) {
        log::warn(log::str("plan.ifc: level ", li + 1, ": left out ", outlines.dropped_walls,
                           " walls and ",
                           outlines.dropped_openings + outlines.unplaced_openings.size(),
                           " openings with no drawable geometry or no wall"));
    }
    std::vector<int> ids;
    for (std::size_t k = 0; k < outlines.walls.size(); ++k) {
        ids.push_back(wall(li, level, outlines, k, storey_placement));
        elements.push_back(ids.back());
    }
    for (const auto& o : outlines.openings) {
        const model::WallOutline& w = outlines.walls[o.outline];
        const double height = wall_height(level.walls[w.wall], level, options_);
        opening(li, level, o, w, height, ids[o.outline], wall_placements_[o.outline], elements);
    }
    materials(li, outlines, ids);
    wall_placements_.clear();
    return ids;
}

// A wall: placed at its centre line's start, x along the wall; the axis from 0 to its length,
// the body the plan views' outline (reaching on at junctions) extruded to the wall's height.
int IfcWriter::wall(std::size_t li, const model::Level& level, const model::LevelOutlines& outlines,
                    std::size_t k, int storey_placement) {
    const model::WallOutline& w = outlines.walls[k];
    const model::Wall& wall = level.walls[w.wall];
    const double height = wall_height(wall, level, options_);
    const int placement = local_placement(storey_placement, w.a.x(), w.a.y(), 0, w.u.x(), w.u.y());
    wall_placements_.push_back(placement);
    const int line =
        file_.add("IFCPOLYLINE", {refs({point(Vec2(0, 0)), point(Vec2(w.length, 0))})});
    const int axis = shape(axis_, "Axis", "Curve2D", {line});
    const double body_length = w.length + w.extend_a + w.extend_b;
    const int solid =
        box((w.length + w.extend_b - w.extend_a) / 2, 0, body_length, w.thickness, 0, height);
    const int body = shape(body_, "Body", "SweptSolid", {solid});
    const std::string key = std::to_string(li) + "/" + wall.id;
    const std::string note =
        w.assumed ? log::str("thickness not measured: ", w.thickness, " m assumed") : "";
    const int id = add("IFCWALL", root("wall/" + key, wall.id.empty() ? "Wall" : wall.id, note),
                       {kUnset, ref(placement), ref(product_shape({axis, body})),
                        wall.id.empty() ? kUnset : text(wall.id), enumeration("STANDARD")});
    // Base quantities on the centre line (the body's reach past junctions is shared with the
    // wall it meets, and counted there).
    double opening_area = 0;
    for (const auto& o : outlines.openings) {
        if (o.outline != k) continue;
        const model::Opening& op = level.openings[o.opening];
        const double top = std::clamp(op.top_m, 0.0, height),
                     bottom = std::clamp(op.bottom_m, 0.0, top);
        opening_area += (o.s1 - o.s0) * (top - bottom);
    }
    const double side = w.length * height;
    quantities("wall/" + key, id, "Qto_WallBaseQuantities",
               {quantity("IFCQUANTITYLENGTH", "Length", w.length),
                quantity("IFCQUANTITYLENGTH", "Width", w.thickness),
                quantity("IFCQUANTITYLENGTH", "Height", height),
                quantity("IFCQUANTITYAREA", "GrossFootprintArea", w.length * w.thickness),
                quantity("IFCQUANTITYAREA", "GrossSideArea", side),
                quantity("IFCQUANTITYAREA", "NetSideArea", side - opening_area),
                quantity("IFCQUANTITYVOLUME", "GrossVolume", side * w.thickness),
                quantity("IFCQUANTITYVOLUME", "NetVolume", (side - opening_area) * w.thickness)});
    return id;
}

// An opening through the whole wall (10 cm deeper on each side, so that its void cuts cleanly)
// from its bottom to its top, placed on the wall at its start along the wall; a door or window
// fills it with a panel on the wall's centre line.
void IfcWriter::opening(std::size_t li, const model::Level& level, const model::OpeningOnWall& o,
                        const model::WallOutline& w, double height, int wall_id, int wall_placement,
                        std::vector<int>& elements) {
    const model::Opening& op = level.openings[o.opening];
    double top = std::isfinite(op.top_m) ? std::clamp(op.top_m, 0.0, height) : height;
    double bottom = std::isfinite(op.bottom_m) ? std::clamp(op.bottom_m, 0.0, top) : 0.0;
    if (top - bottom < 0.01) {
        log::warn(log::str("plan.ifc: opening ", op.id, " has no height; left out"));
        return;
    }
    const double width = o.s1 - o.s0;
    const std::string key =
        std::to_string(li) + "/" + (op.id.empty() ? std::to_string(o.opening) : op.id);
    const int placement = local_placement(wall_placement, o.s0, 0, bottom);
    const int cut = box(width / 2, 0, width, w.thickness + 0.2, 0, top - bottom);
    const int void_id = add(
        "IFCOPENINGELEMENT", root("opening/" + key, op.id.empty() ? "Opening" : op.id),
        {kUnset, ref(placement), ref(product_shape({shape(body_, "Body", "SweptSolid", {cut})})),
         kUnset, enumeration("OPENING")});
    add("IFCRELVOIDSELEMENT", root("voids/" + key, ""), {ref(wall_id), ref(void_id)});
    if (op.type == model::OpeningType::kOpening) return;
    const bool door = op.type == model::OpeningType::kDoor;
    const int panel = box(width / 2, 0, width, std::min(0.05, w.thickness), 0, top - bottom);
    const int fill_placement = local_placement(placement, 0, 0, 0);
    const std::string name = op.id.empty() ? (door ? "Door" : "Window") : op.id;
    const int fill =
        add(door ? "IFCDOOR" : "IFCWINDOW", root((door ? "door/" : "window/") + key, name),
            {kUnset, ref(fill_placement),
             ref(product_shape({shape(body_, "Body", "SweptSolid", {panel})})),
             op.id.empty() ? kUnset : text(op.id), real(top - bottom), real(width),
             enumeration(door ? "DOOR" : "WINDOW"),
             enumeration(door ? "NOTDEFINED" : "SINGLE_PANEL"), kUnset});
    add("IFCRELFILLSELEMENT", root("fills/" + key, ""), {ref(void_id), ref(fill)});
    elements.push_back(fill);
}

// One material layer set per wall thickness (to the millimetre), its layer centred on the axis.
void IfcWriter::materials(std::size_t li, const model::LevelOutlines& outlines,
                          const std::vector<int>& wall_ids) {
    std::map<long, std::vector<int>> by_thickness;
    for (std::size_t k = 0; k < outlines.walls.size(); ++k) {
        by_thickness[std::lround(outlines.walls[k].thickness * 1000)].push_back(wall_ids[k]);
    }
    for (const auto& [mm, walls] : by_thickness) {
        const double t = static_cast<double>(mm) / 1000;
        const std::string name = "Wall " + std::to_string(mm) + " mm";
        const int material = file_.add("IFCMATERIAL", {text("Wall"), kUnset, text("Wall")});
        const int layer = file_.add("IFCMATERIALLAYER", {ref(material), real(t), kUnset,
                                                         text("Core"), kUnset, kUnset, kUnset});
        const int set = file_.add("IFCMATERIALLAYERSET", {refs({layer}), text(name), kUnset});
        const int usage = file_.add(
            "IFCMATERIALLAYERSETUSAGE",
            {ref(set), enumeration("AXIS2"), enumeration("POSITIVE"), real(-t / 2), kUnset});
        add("IFCRELASSOCIATESMATERIAL",
            root("material/" + std::to_string(li) + "/" + std::to_string(mm), ""),
            {refs(walls), ref(usage)});
    }
}

// Rooms: the interior polygon extruded from the floor to the (median) ceiling height.
std::vector<int> IfcWriter::spaces(std::size_t li, int storey_placement) {
    const model::Level& level = plan_.levels[li];
    std::vector<int> ids;
    for (std::size_t r = 0; r < level.rooms.size(); ++r) {
        const model::Room& room = level.rooms[r];
        std::vector<Vec2> polygon = room.polygon;
        if (polygon.size() < 3 || !std::all_of(polygon.begin(), polygon.end(), model::drawable)) {
            log::warn(log::str("plan.ifc: room ", room.id, " has no drawable polygon; left out"));
            continue;
        }
        if (model::polygon_area(polygon) < 0) std::reverse(polygon.begin(), polygon.end());
        std::vector<int> points;
        points.reserve(polygon.size() + 1);
        for (const auto& p : polygon) points.push_back(point(p));
        points.push_back(points.front());  // IfcPolyline closes by repeating its first point
        const double area = std::abs(model::polygon_area(polygon));
        const double height = std::isfinite(room.ceiling_height_m) && room.ceiling_height_m > 0
                                  ? room.ceiling_height_m
                                  : wall_height(model::Wall{}, level, options_);
        const int outline = file_.add("IFCPOLYLINE", {refs(points)});
        const int profile =
            file_.add("IFCARBITRARYCLOSEDPROFILEDEF", {enumeration("AREA"), kUnset, ref(outline)});
        const int solid = extrusion(profile, 0, height);
        const std::string key =
            std::to_string(li) + "/" + (room.id.empty() ? std::to_string(r) : room.id);
        const std::string name = room.name.empty() ? "Room " + std::to_string(r + 1) : room.name;
        const int space =
            add("IFCSPACE", root("space/" + key, name),
                {kUnset, ref(local_placement(storey_placement, 0, 0, 0)),
                 ref(product_shape({shape(body_, "Body", "SweptSolid", {solid})})), text(name),
                 enumeration("ELEMENT"), enumeration("INTERNAL"), kUnset});
        quantities(
            "space/" + key, space, "Qto_SpaceBaseQuantities",
            {quantity("IFCQUANTITYLENGTH", "Height", height),
             quantity("IFCQUANTITYAREA", "NetFloorArea", area),
             quantity("IFCQUANTITYLENGTH", "NetPerimeter", model::polygon_perimeter(polygon)),
             quantity("IFCQUANTITYVOLUME", "NetVolume", area * height)});
        ids.push_back(space);
    }
    return ids;
}

}  // namespace

void IfcOptions::validate() const {
    auto positive = [](double v, double max) { return std::isfinite(v) && v > 0 && v <= max; };
    if (!positive(default_wall_thickness_m, 2.0))
        throw UsageError("ifc", "", "default_wall_thickness_m", "must be in (0, 2] m");
    if (!positive(default_height_m, 100.0))
        throw UsageError("ifc", "", "default_height_m", "must be in (0, 100] m");
    parse_timestamp(timestamp);
}

void write_ifc(const model::FloorPlan& plan, const std::string& path, const IfcOptions& options) {
    options.validate();
    const auto [stamp, seconds] = parse_timestamp(options.timestamp);
    StepFile file = IfcWriter(plan, options, seconds).run();
    const std::string name = std::filesystem::path(path).filename().string();
    write_file_atomic(path, file.text(name, "ViewDefinition [DesignTransferView_V1.0]", stamp,
                                      std::string("floorscan ") + kVersion));
}

}  // namespace floorscan::exporter
